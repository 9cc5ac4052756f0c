// comedi_vm_leakd: leakd's own pieces (ComediDaq, the HAL's conversions, leakd::core::Engine)
// against the kernel's comedi_test driver, inside the VM of scripts/comedi-vm-test.
//
//   comedi_vm_leakd run CONFIG SCENARIO PLANT_BINARY
//       forks the plant side (comedi_vm_plant), runs the scenario in lockstep through the
//       loopback, applies the scenario's valve commands through the AO channels, and scores
//       the detection and isolation against the plant's truth (issue 3's accuracy).
//   comedi_vm_leakd checks CONFIG COMEDI_TEST_KO
//       the loopback's fidelity (every signal within one LSB both ways) and the error paths:
//       no device, a channel or range the board does not have, a locked subdevice, failed
//       reads counted and retried, a vanished device reported and reopened.
//
// Every check prints "CHECK <name>: ok|FAILED <why>"; the last line is
// "COMEDI-VM <mode>: PASS" or "COMEDI-VM <mode>: FAIL (<n> failed)".

#include <atomic>
#include <chrono>
#include <cmath>
#include <comedi.h>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <new>
#include <string>
#include <sys/ioctl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include "leakd/config/config.hpp"
#include "leakd/core/engine.hpp"
#include "leakd/hal/comedi_daq.hpp"
#include "leakd/hal/comedi_settings.hpp"
#include "leakd/hal/driver_registry.hpp"
#include "leakd/hal/input_conversion.hpp"
#include "leakd/hal/valve_outputs.hpp"
#include "leakd/scenario/scenario.hpp"
#include "lockstep.hpp"
#include "loopback_wires.hpp"

// Allocations are counted over the real-time part of each cycle (read, convert, step, write).
#include "counting_new.hpp"

namespace {

using namespace leakd;
using comedi_vm::Kind;

int g_failed = 0;

void check(bool ok, const std::string& name, const std::string& why = "") {
    std::printf("CHECK %s: %s%s\n", name.c_str(), ok ? "ok" : "FAILED ", ok ? "" : why.c_str());
    std::fflush(stdout);
    if (!ok) ++g_failed;
}

/// The DaqError message of configure(), or "" when it succeeded.
std::string configure_error(hal::ComediDaq& daq) {
    try {
        daq.configure();
    } catch (const hal::DaqError& e) {
        return e.what();
    }
    return "";
}

bool contains(const std::string& s, const std::string& part) {
    return s.find(part) != std::string::npos;
}

int finish(const char* mode) {
    if (g_failed == 0)
        std::printf("COMEDI-VM %s: PASS\n", mode);
    else
        std::printf("COMEDI-VM %s: FAIL (%d failed)\n", mode, g_failed);
    std::fflush(stdout);
    return g_failed == 0 ? 0 : 1;
}

// ---------------------------------------------------------------------------------------------
// run: the shortened experiment through the kernel driver

std::string json_number(double v) {
    if (!std::isfinite(v)) return "null";
    char b[64];
    std::snprintf(b, sizeof b, "%.6g", v);
    return b;
}

int run(const std::string& config_path, const std::string& scenario_path,
        const std::string& plant_binary) {
    const auto started = std::chrono::steady_clock::now();
    const common::Config cfg = common::load_config(config_path);
    const plant::Scenario scenario = common::load_scenario(scenario_path, cfg);
    const double dt = cfg.engine.sample_period_s;

    int to_plant[2], to_leakd[2];
    if (::pipe(to_plant) != 0 || ::pipe(to_leakd) != 0) throw std::runtime_error("pipe failed");
    const pid_t child = ::fork();
    if (child < 0) throw std::runtime_error("fork failed");
    if (child == 0) {
        ::close(to_plant[1]);
        ::close(to_leakd[0]);
        const std::string in = std::to_string(to_plant[0]), out = std::to_string(to_leakd[1]);
        ::execl(plant_binary.c_str(), plant_binary.c_str(), config_path.c_str(),
                scenario_path.c_str(), in.c_str(), out.c_str(), static_cast<char*>(nullptr));
        std::perror("exec comedi_vm_plant");
        std::_Exit(127);
    }
    ::close(to_plant[0]);
    ::close(to_leakd[1]);
    const int in = to_leakd[0], out = to_plant[1];

    hal::ComediDaq daq(cfg.daq);
    daq.configure();
    std::printf("leakd side: %s\n", daq.description().c_str());
    const hal::InputConversion conv(cfg.daq);
    const hal::ValveOutputs valves(cfg.daq);
    core::Engine engine(cfg.engine);
    // The same engine on the plant's own volts, converted without the kernel in between: what
    // the kernel's path must reproduce.
    core::Engine reference(cfg.engine);
    daq.activate(valves.safe());

    // The operator's valve commands of the scenario, resolved to output indices up front.
    struct Command {
        double t_s;
        std::size_t output;
        double percent;
    };
    std::vector<Command> commands;
    for (const auto& c : scenario.valve_commands) {
        const std::size_t i = valves.index_of(c.valve);
        if (i == hal::ValveOutputs::npos)
            throw std::runtime_error("valve command for " + c.valve + ", which no AO drives");
        commands.push_back({c.t_s, i, c.open_percent});
    }
    std::array<double, hal::max_outputs> percent{};
    for (std::size_t i = 0; i < valves.count(); ++i)
        percent[i] = valves.safe_percent(i);

    const auto n = static_cast<std::uint64_t>(std::llround(scenario.duration_s / dt));
    std::vector<double> alarms;
    alarms.reserve(64);
    hal::InputFrame frame;
    hal::ConvertedInput sample;
    hal::OutputFrame drive;
    core::Estimate e, ref_e;
    hal::InputFrame ref_frame;
    hal::ConvertedInput ref_sample;
    double worst_wire_v = 0.0, first_ref_alarm = NAN;
    std::size_t next_command = 0;
    std::uint64_t read_failures = 0, fault_samples = 0;
    g_allocations = 0;
    for (std::uint64_t k = 0; k < n; ++k) {
        comedi_vm::ToLeakd msg;
        if (!comedi_vm::receive(in, msg) || msg.kind != Kind::sample)
            throw std::runtime_error("the plant side stopped at cycle " + std::to_string(k));
        const double t = static_cast<double>(k) * dt;
        g_counting = true;
        const hal::IoResult r = daq.read(frame);
        if (r.ok()) {
            conv.convert(frame, t, sample);
        } else {
            hal::InputConversion::mark_failed(t, sample);
            ++read_failures;
        }
        e = engine.step(sample.sample);
        while (next_command < commands.size() && commands[next_command].t_s <= t) {
            percent[commands[next_command].output] = commands[next_command].percent;
            ++next_command;
        }
        valves.fill(drive, percent);
        const hal::IoResult w = daq.write(drive);
        g_counting = false;
        if (!w.ok()) throw std::runtime_error("write failed: " + daq.last_error());
        if (e.events & core::event::alarm) alarms.push_back(e.t_s);
        for (std::size_t i = 0; i < 4; ++i) {
            ref_frame.volts[i] = msg.volts[i];
            if (r.ok())
                worst_wire_v = std::max(worst_wire_v, std::abs(frame.volts[i] - msg.volts[i]));
        }
        conv.convert(ref_frame, t, ref_sample);
        ref_e = reference.step(ref_sample.sample);
        if ((ref_e.events & core::event::alarm) && std::isnan(first_ref_alarm))
            first_ref_alarm = ref_e.t_s;
        if (e.state == core::EngineState::fault) ++fault_samples;
        if (!comedi_vm::send(out, comedi_vm::ToPlant{Kind::done, k})) return 1;
    }
    // The plant has put sample n on the wires already; it is not read. Then the truth.
    comedi_vm::ToLeakd truth;
    bool got_truth = comedi_vm::receive(in, truth) && truth.kind == Kind::sample;
    comedi_vm::send(out, comedi_vm::ToPlant{Kind::stop, n});
    got_truth = got_truth && comedi_vm::receive(in, truth) && truth.kind == Kind::truth;
    int status = 0;
    ::waitpid(child, &status, 0);
    daq.deactivate(valves.safe());
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

    const double pos = e.position_mean_m;
    const double err = pos - truth.leak_position_m;
    const double first = alarms.empty() ? NAN : alarms.front();
    std::printf(
        "{\"samples\":%llu,\"alarm_times_s\":[%s],\"first_alarm_s\":%s,\"position_m\":%s,"
        "\"position_std_m\":%s,\"leak_flow_m3s\":%s,\"friction_frozen\":%s,"
        "\"final_state\":\"%s\",\"truth\":{\"leak_start_s\":%s,\"position_m\":%s,"
        "\"leak_flow_m3s\":%s,\"valve_percent_seen\":%s},\"detection_delay_s\":%s,"
        "\"position_error_m\":%s,\"read_failures\":%llu,\"fault_samples\":%llu,"
        "\"allocations_in_cycles\":%ld,\"mean_friction_plant\":%s,\"wire_worst_v\":%s,"
        "\"reference\":{\"first_alarm_s\":%s,\"position_m\":%s},\"wall_s\":%s,"
        "\"plant_wall_s\":%s}\n",
        static_cast<unsigned long long>(n),
        alarms.empty() ? "" : json_number(alarms.front()).c_str(), json_number(first).c_str(),
        json_number(pos).c_str(), json_number(e.position_std_m).c_str(),
        json_number(e.leak_flow_m3s).c_str(), json_number(e.friction_frozen).c_str(),
        std::string(core::state_name(e.state)).c_str(), json_number(truth.leak_start_s).c_str(),
        json_number(truth.leak_position_m).c_str(), json_number(truth.leak_flow_m3s).c_str(),
        json_number(truth.valve_percent_seen).c_str(),
        json_number(first - truth.leak_start_s).c_str(), json_number(err).c_str(),
        static_cast<unsigned long long>(read_failures),
        static_cast<unsigned long long>(fault_samples), g_allocations.load(),
        json_number(truth.mean_friction).c_str(), json_number(worst_wire_v).c_str(),
        json_number(first_ref_alarm).c_str(), json_number(ref_e.position_mean_m).c_str(),
        json_number(wall).c_str(), json_number(truth.wall_s).c_str());

    check(got_truth && WIFEXITED(status) && WEXITSTATUS(status) == 0,
          "plant side finished and sent its truth",
          std::string(got_truth ? "" : "no truth message; ") + "wait status " +
              std::to_string(status));
    check(truth.valve_percent_seen > 99.0, "valve drive read back through AO->AI",
          "largest opening seen by the plant " + json_number(truth.valve_percent_seen) + " %");
    check(read_failures == 0, "no failed read", std::to_string(read_failures) + " failed");
    check(g_allocations.load() == 0, "no allocation in read/convert/step/write",
          std::to_string(g_allocations.load()) + " allocations");
    const double lsb = (cfg.daq.ai_span.max_v - cfg.daq.ai_span.min_v) /
                       static_cast<double>((1u << cfg.daq.board.bits) - 1);
    check(worst_wire_v <= lsb, "every sample within one LSB of the plant's volts",
          "worst " + json_number(worst_wire_v) + " V, LSB " + json_number(lsb) + " V");
    check(std::abs(first - first_ref_alarm) <= dt && std::abs(pos - ref_e.position_mean_m) <= 0.05,
          "the kernel path gives the reference's alarm and position",
          "alarm " + json_number(first) + " vs " + json_number(first_ref_alarm) + " s, position " +
              json_number(pos) + " vs " + json_number(ref_e.position_mean_m) + " m");
    check(
        !alarms.empty() && first >= truth.leak_start_s, "alarm after the leak, none before",
        "first alarm " + json_number(first) + " s, leak " + json_number(truth.leak_start_s) + " s");
    check(!alarms.empty() && first - truth.leak_start_s <= 60.0, "alarm within 60 s",
          "delay " + json_number(first - truth.leak_start_s) + " s");
    check(
        std::isfinite(pos) && std::abs(err) <= 2.5, "|position error| <= 2.5 m",
        "position " + json_number(pos) + " m, truth " + json_number(truth.leak_position_m) + " m");
    return finish("run");
}

// ---------------------------------------------------------------------------------------------
// checks: fidelity of the loopback and the error paths

void fidelity(const common::DaqConfig& cfg) {
    // leakd's AI channels are written by the plant wires; leakd's AO channels are read by them.
    std::vector<unsigned> ai, ao;
    for (const auto& i : cfg.inputs)
        ai.push_back(static_cast<unsigned>(i.channel));
    for (const auto& o : cfg.outputs)
        ao.push_back(static_cast<unsigned>(o.channel));
    comedi_vm::LoopbackWires wires(cfg.settings<hal::ComediSettings>().device, ai, ao,
                                   cfg.ai_span.min_v, cfg.ai_span.max_v);
    hal::ComediDaq daq(cfg);
    daq.configure();
    const hal::InputConversion conv(cfg);
    const hal::ValveOutputs valves(cfg);
    daq.activate(valves.safe());
    double worst_in = 0.0, worst_value = 0.0, worst_out = 0.0;
    bool io_ok = true;
    for (int step = 0; step <= 200; ++step) {
        // 0 → 25 mA on every input (through open loop, saturation, measurement and short).
        const double ma = 25.0 * step / 200.0;
        std::array<double, 4> volts{};
        for (std::size_t i = 0; i < 4; ++i)
            volts[i] = conv.ma_to_volts(static_cast<core::Channel>(i), ma + 0.01 * double(i));
        io_ok = io_ok && wires.write(volts.data());
        hal::InputFrame f;
        io_ok = io_ok && daq.read(f).ok();
        hal::ConvertedInput c;
        conv.convert(f, 0.0, c);
        for (std::size_t i = 0; i < 4; ++i) {
            const auto ch = static_cast<core::Channel>(i);
            worst_in = std::max(worst_in, std::abs(f.volts[i] - volts[i]));
            // One count in engineering units: LSB / (V per mA) / 16 mA · the sensor's span.
            const auto& in = cfg.inputs[i];
            const double lsb_value =
                wires.lsb_v() / in.volts_per_ma / 16.0 * std::abs(in.at_20ma - in.at_4ma);
            const double want = conv.ma_to_value(ch, ma + 0.01 * static_cast<double>(i));
            worst_value = std::max(worst_value, std::abs(c.sample.value(ch) - want) / lsb_value);
        }
        // Valves 0 → 100 %.
        std::array<double, hal::max_outputs> pct{};
        for (std::size_t j = 0; j < valves.count(); ++j)
            pct[j] = step / 2.0;
        hal::OutputFrame of;
        valves.fill(of, pct);
        io_ok = io_ok && daq.write(of).ok();
        std::array<double, hal::max_outputs> back{};
        io_ok = io_ok && wires.read(back.data());
        for (std::size_t j = 0; j < valves.count(); ++j)
            worst_out = std::max(worst_out, std::abs(back[j] - of.volts[j]));
    }
    check(io_ok, "loopback transfers", daq.last_error());
    const double lsb = wires.lsb_v();
    char b[160];
    std::snprintf(b, sizeof b, "worst %.3g V, LSB %.3g V", worst_in, lsb);
    check(worst_in <= lsb, "AI volts within one LSB of what the plant wrote", b);
    std::printf("  inputs: worst %.3g V (%.2f LSB); values: worst %.2f LSB\n", worst_in,
                worst_in / lsb, worst_value);
    check(worst_value <= 1.0, "engineering values within one LSB", std::to_string(worst_value));
    std::snprintf(b, sizeof b, "worst %.3g V, LSB %.3g V", worst_out, lsb);
    check(worst_out <= lsb, "AO volts within one LSB of what leakd wrote", b);
    std::printf("  outputs: worst %.3g V (%.2f LSB)\n", worst_out, worst_out / lsb);

    // NAMUR through the kernel: an open loop (0 mA) and a short (25 mA) on h_out.
    std::array<double, 4> v{};
    for (std::size_t i = 0; i < 4; ++i)
        v[i] = conv.ma_to_volts(static_cast<core::Channel>(i), 12.0);
    v[3] = conv.ma_to_volts(core::Channel::h_out, 0.0);
    wires.write(v.data());
    hal::InputFrame f;
    hal::ConvertedInput c;
    daq.read(f);
    conv.convert(f, 0.0, c);
    check(c.sample.status[3] == core::ChannelStatus::open_loop &&
              c.sample.status[0] == core::ChannelStatus::ok,
          "open loop seen through the kernel", std::string(core::status_name(c.sample.status[3])));
    v[3] = conv.ma_to_volts(core::Channel::h_out, 25.0);
    wires.write(v.data());
    daq.read(f);
    conv.convert(f, 0.0, c);
    check(c.sample.status[3] == core::ChannelStatus::short_circuit,
          "short circuit seen through the kernel",
          std::string(core::status_name(c.sample.status[3])));
    {
        // The settling wait: a dummy read, INSN_WAIT, the real read, in the same list.
        auto slow = cfg;
        slow.settings<hal::ComediSettings>().settle_s = 50e-6;
        hal::ComediDaq settled(slow);
        const std::string m = configure_error(settled);
        hal::InputFrame sf;
        const bool ok = m.empty() && settled.read(sf).ok();
        double worst = 0.0;
        for (std::size_t i = 0; ok && i < 4; ++i)
            worst = std::max(worst, std::abs(sf.volts[i] - v[i]));
        check(ok && worst <= wires.lsb_v(), "a read with a settling wait (INSN_WAIT 50 us)",
              m + settled.last_error() + " worst " + std::to_string(worst) + " V");
    }
    daq.deactivate(valves.safe());
}

void error_paths(const common::DaqConfig& good, const std::string& comedi_test_ko) {
    {
        auto c = good;
        c.settings<hal::ComediSettings>().device = "/dev/comedi7";
        hal::ComediDaq daq(c);
        const std::string m = configure_error(daq);
        std::printf("  no device: %s\n", m.c_str());
        check(contains(m, "cannot open /dev/comedi7"), "no device is named", m);
        hal::InputFrame f;
        check(daq.read(f).status == hal::IoStatus::device_lost, "read without a device",
              daq.last_error());
    }
    {
        auto c = good;
        c.inputs[3].channel = 12;
        hal::ComediDaq daq(c);
        const std::string m = configure_error(daq);
        std::printf("  wrong channel: %s\n", m.c_str());
        check(contains(m, "AI subdevice 0 channel 12 (h_out) does not exist") &&
                  contains(m, "8 channels"),
              "a channel the board does not have is named", m);
    }
    {
        auto c = good;
        c.outputs[0].channel = 9;
        hal::ComediDaq daq(c);
        const std::string m = configure_error(daq);
        std::printf("  wrong AO channel: %s\n", m.c_str());
        check(contains(m, "AO subdevice 1 channel 9 (" + c.outputs[0].valve + ") does not exist"),
              "an AO channel the board does not have is named", m);
    }
    {
        auto c = good;
        c.ai_span = {-20.0, 20.0};
        hal::ComediDaq daq(c);
        const std::string m = configure_error(daq);
        std::printf("  wrong range: %s\n", m.c_str());
        check(contains(m, "no range holds the configured span [-20, 20] V") &&
                  contains(m, "[-10, 10] V"),
              "a span no range holds is named with the board's ranges", m);
    }
    {
        auto c = good;
        c.ai_span = {-4.0, 4.0};  // comedi_find_range picks the smallest that holds it: ±5 V
        hal::ComediDaq daq(c);
        const std::string m = configure_error(daq);
        check(m.empty() && contains(daq.description(), "range 1 [-5, 5] V"),
              "the smallest range holding the span is chosen", m + daq.description());
    }
    {
        auto c = good;
        c.ai_aref = common::AnalogReference::diff;
        hal::ComediDaq daq(c);
        const std::string m = configure_error(daq);
        std::printf("  aref: %s\n", m.c_str());
        check(contains(m, "does not support aref diff"), "an unsupported aref is named", m);
    }
    {
        auto c = good;
        c.settings<hal::ComediSettings>().require_calibration = true;
        hal::ComediDaq daq(c);
        const std::string m = configure_error(daq);
        std::printf("  calibration: %s\n", m.c_str());
        check(contains(m, "no calibration file") && contains(m, "comedi_calibrate"),
              "a required calibration that is missing is named", m);
    }
    {
        // The lock: a second locking user is refused; a non-locking one cannot transfer.
        auto locked = good;
        locked.settings<hal::ComediSettings>().lock = true;
        hal::ComediDaq a(locked);
        check(configure_error(a).empty(), "lock taken", a.last_error());
        hal::ComediDaq b(locked);
        const std::string m = configure_error(b);
        std::printf("  locked: %s\n", m.c_str());
        check(contains(m, "cannot lock AI subdevice 0"), "a locked subdevice is named", m);
        auto open = good;
        open.settings<hal::ComediSettings>().lock = false;
        open.read_retries = 2;
        open.max_consecutive_failures = 3;
        hal::ComediDaq d(open);
        check(configure_error(d).empty(), "configure without lock", d.last_error());
        hal::InputFrame f;
        const auto r1 = d.read(f);
        std::printf("  read of a locked subdevice: %s\n", d.last_error().c_str());
        check(r1.status == hal::IoStatus::failed && contains(d.last_error(), "read failed"),
              "a failed read is reported with comedi_strerror", d.last_error());
        check(d.counters().read_failures == 1 && d.counters().read_retries == 2,
              "a failed read is retried and counted",
              std::to_string(d.counters().read_failures) + " failures, " +
                  std::to_string(d.counters().read_retries) + " retries");
        hal::ConvertedInput c;
        hal::InputConversion::mark_failed(0.0, c);
        bool all = true;
        for (auto s : c.sample.status)
            all = all && s == core::ChannelStatus::daq_error;
        check(all, "a failed read marks every channel daq_error");
        d.read(f);
        const auto r3 = d.read(f);
        // The driver reports each call; the limit on failed cycles is the loop's
        // (daemon::Cycle, its daq_failures reason), counted once.
        check(r3.status == hal::IoStatus::failed,
              "max_consecutive failed cycles are still failed ones to the driver",
              std::to_string(static_cast<int>(r3.status)));
        a.deactivate(hal::OutputFrame{});  // releases the lock
        check(d.reopen() && d.read(f).ok(), "reads succeed again once the lock is released",
              d.last_error());
    }
    {
        // The device vanishes: the board is unconfigured under leakd (as comedi_config -r
        // does), then the driver is reloaded.
        hal::ComediDaq daq(good);
        check(configure_error(daq).empty(), "configure before the device vanishes",
              daq.last_error());
        const hal::ValveOutputs valves(good);
        daq.activate(valves.safe());
        hal::InputFrame f;
        check(daq.read(f).ok(), "read before the device vanishes", daq.last_error());
        comedi_t* admin = comedi_open(good.settings<hal::ComediSettings>().device.c_str());
        const int rc = admin ? ::ioctl(comedi_fileno(admin), COMEDI_DEVCONFIG, nullptr) : -1;
        const int detach_errno = errno;
        if (admin) comedi_close(admin);
        check(rc == 0, "detach the board (COMEDI_DEVCONFIG NULL)",
              std::string(std::strerror(detach_errno)));
        const auto r = daq.read(f);
        std::printf("  vanished: %s\n", daq.last_error().c_str());
        check(r.status == hal::IoStatus::device_lost, "a vanished device is reported lost",
              std::to_string(static_cast<int>(r.status)) + " " + daq.last_error());
        check(!daq.write(valves.safe()).ok(), "a write to a vanished device fails, no crash");
        const bool early = daq.reopen();
        std::printf("  reopen while absent: %s\n", daq.last_error().c_str());
        check(!early, "reopen() is false while the device is absent", daq.last_error());
        const std::string reload = "rmmod comedi_test && insmod " + comedi_test_ko;
        const int sys = std::system(reload.c_str());
        check(sys == 0, "driver reloaded", reload);
        bool back = false;
        for (int i = 0; i < 50 && !back; ++i) {
            back = daq.reopen();
            if (!back) ::usleep(100000);
        }
        check(back, "reopen() succeeds once the device is back", daq.last_error());
        check(back && daq.read(f).ok(), "reads succeed after reopen", daq.last_error());
        check(daq.counters().reopens >= 1, "reopens counted");
        daq.deactivate(valves.safe());
    }
}

int checks(const std::string& config_path, const std::string& comedi_test_ko) {
    const common::Config cfg = common::load_config(config_path);
    fidelity(cfg.daq);
    error_paths(cfg.daq, comedi_test_ko);
    return finish("checks");
}

}  // namespace

int main(int argc, char** argv) {
    try {
        leakd::hal::register_linked_drivers();
        const std::string mode = argc > 1 ? argv[1] : "";
        if (mode == "run" && argc == 5) return run(argv[2], argv[3], argv[4]);
        if (mode == "checks" && argc == 4) return checks(argv[2], argv[3]);
        std::fprintf(stderr,
                     "usage: comedi_vm_leakd run CONFIG SCENARIO PLANT_BINARY\n"
                     "       comedi_vm_leakd checks CONFIG COMEDI_TEST_KO\n");
        return 2;
    } catch (const std::exception& e) {
        std::printf("comedi_vm_leakd: %s\nCOMEDI-VM %s: FAIL (error)\n", e.what(),
                    argc > 1 ? argv[1] : "?");
        return 1;
    }
}
