// TLS and credentials with a real broker (issue 16 §2, docs/fleet.md "Security"): a throw-away CA,
// a server certificate for 127.0.0.1/localhost and a client certificate made with the openssl CLI
// in a temporary directory; mosquitto on a loopback TLS listener that requires a client
// certificate and a password (mosquitto_passwd -b), anonymous clients refused. leakd on SimDaq
// publishes through it with mqtt.tls.* and mqtt.username/password_file; a subscriber with TLS and
// credentials gets the pipeline's retained state. A wrong password and a CA that did not sign the
// broker's certificate are refused: leakd runs on, its loop untouched (no deadline missed on the
// real clock), and says why in its log (the journal under systemd) and in `leakctl status`.

#include <chrono>
#include <fstream>
#include <functional>
#include <optional>
#include <string>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "leakd_process.hpp"
#include "mqtt_broker.hpp"

namespace {

using leakd::hil::Broker;
using leakd::hil::json;
using leakd::hil::Leakd;
using leakd::hil::LeakdArgs;
using leakd::hil::of_kind;
using leakd::hil::read_text;
using leakd::hil::sh;
using leakd::hil::Subscriber;
using leakd::hil::SubscriberAuth;
using leakd::hil::TempDir;
using leakd::hil::wait_for;
using testing::HasSubstr;
using clock_type = std::chrono::steady_clock;

const std::string user = "north-main-2";
const std::string password = "correct horse battery staple";

void write_file(const std::string& path, const std::string& text) {
    std::ofstream(path) << text;
}

/// Runs a command; a failure fails the test with its output.
void run(const std::string& cmd) {
    const auto r = sh(cmd);
    ASSERT_EQ(r.code, 0) << cmd << "\n" << r.out;
}

/// The throw-away PKI of one test: `ca` signs the broker's and the client's certificates;
/// `other_ca` signs nothing of the broker's.
struct Pki {
    TempDir dir;
    std::string ca, other_ca, server_cert, server_key, client_cert, client_key, passwd;

    // One EC key and a certificate signed by `signer` (itself when empty), extensions `ext`.
    void make(const std::string& name, const std::string& cn, const std::string& signer,
              const std::string& ext) {
        const std::string d = dir.path + "/";
        write_file(d + name + ".ext", ext);
        run("openssl req -new -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -keyout " +
            d + name + ".key -out " + d + name + ".csr -subj '/CN=" + cn + "' 2>&1");
        const std::string sign = signer.empty() ? "-signkey " + d + name + ".key"
                                                : "-CA " + d + signer + ".crt -CAkey " + d +
                                                      signer + ".key -CAcreateserial";
        run("openssl x509 -req -days 2 -sha256 -in " + d + name + ".csr " + sign + " -out " + d +
            name + ".crt -extfile " + d + name + ".ext 2>&1");
    }

    Pki() {
        const std::string ca_ext =
            "basicConstraints=critical,CA:TRUE\nkeyUsage=critical,keyCertSign,cRLSign\n"
            "subjectKeyIdentifier=hash\n";
        make("ca", "leakd test CA", "", ca_ext);
        make("other-ca", "another CA", "", ca_ext);
        make("server", "127.0.0.1", "ca",
             "basicConstraints=CA:FALSE\nkeyUsage=critical,digitalSignature,keyEncipherment\n"
             "extendedKeyUsage=serverAuth\nsubjectAltName=IP:127.0.0.1,DNS:localhost\n");
        make("client", user, "ca",
             "basicConstraints=CA:FALSE\nkeyUsage=critical,digitalSignature\n"
             "extendedKeyUsage=clientAuth\n");
        const std::string d = dir.path + "/";
        ca = d + "ca.crt";
        other_ca = d + "other-ca.crt";
        server_cert = d + "server.crt";
        server_key = d + "server.key";
        client_cert = d + "client.crt";
        client_key = d + "client.key";
        passwd = d + "passwd";
        run("mosquitto_passwd -c -b " + passwd + " '" + user + "' '" + password + "' 2>&1");
        // The chain as openssl sees it: the server's certificate is the CA's, not the other's.
        run("openssl verify -CAfile " + ca + " " + server_cert + " 2>&1");
        EXPECT_NE(sh("openssl verify -CAfile " + other_ca + " " + server_cert + " 2>&1").code, 0);
    }

    /// The broker's listener: TLS with a client certificate required, a password file, no
    /// anonymous clients.
    [[nodiscard]] std::string broker_security() const {
        return "cafile " + ca + "\ncertfile " + server_cert + "\nkeyfile " + server_key +
               "\nrequire_certificate true\ntls_version tlsv1.2\npassword_file " + passwd +
               "\nallow_anonymous false\n";
    }

    [[nodiscard]] SubscriberAuth subscriber(const std::string& pass = password) const {
        return {.username = user,
                .password = pass,
                .ca_file = ca,
                .cert_file = client_cert,
                .key_file = client_key};
    }
};

/// leakd on SimDaq publishing to 127.0.0.1:`port` with TLS (CA `ca`, the client certificate)
/// and the user name; `auth_set` the password's --set.
LeakdArgs secured(const TempDir& dir, const Pki& pki, int port, const std::string& ca,
                  const std::string& auth_set, bool real_pace) {
    LeakdArgs a{.simulated_clock = false,
                .extra = {"--set", "mqtt.enabled=true",
                          "--set", "mqtt.host=127.0.0.1",
                          "--set", "mqtt.port=" + std::to_string(port),
                          "--set", "mqtt.site=north",
                          "--set", "mqtt.pipeline=main-2",
                          "--set", "mqtt.spool_dir=" + (dir / "spool"),
                          "--set", "mqtt.status_period_s=0.5",
                          "--set", "mqtt.reconnect_min_s=0.2",
                          "--set", "mqtt.reconnect_max_s=0.5",
                          "--set", "mqtt.username=" + user,
                          "--set", auth_set,
                          "--set", "mqtt.tls.ca_file=" + ca,
                          "--set", "mqtt.tls.cert_file=" + pki.client_cert,
                          "--set", "mqtt.tls.key_file=" + pki.client_key}};
    if (!real_pace) {
        a.extra.emplace_back("--time-scale");
        a.extra.emplace_back("50");
    }
    return a;
}

/// A test's throw-away PKI and a broker that requires its client certificate and a password.
class SecuredBroker : public testing::Test {
  protected:
    void SetUp() override {
        ASSERT_FALSE(HasFatalFailure());  // the PKI's openssl commands
        broker.emplace(bdir.path, true, pki.broker_security());
        ASSERT_TRUE(broker->running())
            << read_text(broker->log) << read_text(bdir / "mosquitto.out");
    }
    Pki pki;
    TempDir bdir, dir;
    std::optional<Broker> broker;
};
// Two suites: the refused ones run alone (on the real clock, tests/hil/CMakeLists.txt).
class MqttTls : public SecuredBroker {};
class MqttTlsRefused : public SecuredBroker {};

TEST_F(MqttTls, TlsClientCertificateAndPasswordTheRetainedStateArrives) {
    // The broker enforces both: no password, or no client certificate, and nothing is received.
    Subscriber anonymous(
        broker->port(), "leakd/#", "", true,
        {.ca_file = pki.ca, .cert_file = pki.client_cert, .key_file = pki.client_key});
    Subscriber no_cert(broker->port(), "leakd/#", "", true,
                       {.username = user, .password = password, .ca_file = pki.ca});
    Subscriber sub(broker->port(), "leakd/#", "", true, pki.subscriber());
    ASSERT_TRUE(wait_for([&] { return sub.subscribed(); }, 10)) << read_text(broker->log);
    ASSERT_TRUE(wait_for([&] { return anonymous.connack() > 0; }, 10)) << read_text(broker->log);
    EXPECT_EQ(anonymous.connack(), 5) << "not authorised";

    // The password from a file (mqtt.password_file), as a plant would keep it.
    write_file(dir / "mqtt-password", password + "\n");
    Leakd d(dir, secured(dir, pki, broker->port(), pki.ca,
                         "mqtt.password_file=" + (dir / "mqtt-password"), false));
    ASSERT_TRUE(wait_for(
        [&] {
            const auto m = sub.messages();
            return !of_kind(m, "state", "main-2").empty() &&
                   !of_kind(m, "status", "main-2").empty();
        },
        30))
        << read_text(d.log) << read_text(broker->log);
    const auto state = of_kind(sub.messages(), "state", "main-2").back();
    EXPECT_EQ(state.topic, "leakd/north/main-2/state");
    EXPECT_EQ(state.json["type"], "state");
    EXPECT_EQ(state.json["site"], "north");
    const json s = d.status();
    ASSERT_TRUE(s.is_object()) << read_text(d.log);
    EXPECT_TRUE(s["mqtt"]["connected"].get<bool>()) << s["mqtt"].dump();
    EXPECT_EQ(s["mqtt"]["last_error"], "") << s["mqtt"].dump();
    EXPECT_THAT(read_text(d.log),
                HasSubstr("MQTT: connected to 127.0.0.1:" + std::to_string(broker->port()) +
                          " as leakd-north-main-2"));

    // Retained: a subscriber that comes later (TLS and credentials too) gets the state at once.
    Subscriber late(broker->port(), "leakd/north/main-2/state", "", true, pki.subscriber());
    ASSERT_TRUE(wait_for([&] { return !late.messages().empty(); }, 10)) << read_text(broker->log);
    EXPECT_TRUE(late.messages().front().retained);
    EXPECT_EQ(late.messages().front().json["pipeline"], "main-2");
    EXPECT_TRUE(late.messages().front().json["state"].is_string());

    EXPECT_TRUE(anonymous.messages().empty());
    EXPECT_FALSE(anonymous.subscribed());
    EXPECT_TRUE(no_cert.messages().empty());
    EXPECT_FALSE(no_cert.subscribed());
    EXPECT_EQ(d.terminate(), 0);
}

/// leakd refused by the broker, on the real clock: it runs on, its loop misses no deadline, it
/// logs the reason once (not once per attempt) and `leakctl status` shows it.
void refused_but_running(Leakd& d, const std::string& log_line, const std::string& reason) {
    ASSERT_TRUE(d.wait_for_socket(20)) << read_text(d.log);
    ASSERT_TRUE(wait_for(
        [&] {
            const json s = d.status();
            return s.is_object() && s["mqtt"]["last_error"].get<std::string>() != "";
        },
        20))
        << read_text(d.log);
    const json s0 = d.status();
    const auto t0 = clock_type::now();
    std::this_thread::sleep_for(std::chrono::seconds(6));  // about 12 attempts, 0.5 s apart
    const json s1 = d.status();
    const double wall_s = std::chrono::duration<double>(clock_type::now() - t0).count();
    ASSERT_TRUE(s1.is_object()) << read_text(d.log);
    const json& mq = s1["mqtt"];
    EXPECT_FALSE(mq["connected"].get<bool>());
    EXPECT_EQ(mq["connections"], 0);
    EXPECT_THAT(mq["last_error"].get<std::string>(), HasSubstr(reason)) << mq.dump();
    // The loop: every period of the wall time run (0.118 s), none missed, the DAQ read.
    const double cycles = s1["loop"]["cycles"].get<double>() - s0["loop"]["cycles"].get<double>();
    const double period = s1["loop"]["period_s"].get<double>();
    EXPECT_GT(cycles, 0.9 * wall_s / period) << s1["loop"].dump();
    EXPECT_EQ(s1["loop"]["deadline_misses"], 0) << s1["loop"].dump();
    EXPECT_EQ(s1["loop"]["daq_failures"], 0) << s1["loop"].dump();
    EXPECT_EQ(s1["state"], "MONITORING") << "STARTING for startup_s (60 s), then MONITORING";
    // The log (the journal, under systemd): once, however many attempts.
    const std::string log = read_text(d.log);
    EXPECT_THAT(log, HasSubstr(log_line));
    std::size_t n = 0;
    for (auto p = log.find("MQTT: cannot connect"); p != std::string::npos;
         p = log.find("MQTT: cannot connect", p + 1))
        ++n;
    EXPECT_EQ(n, 1u) << log;
    const auto text = d.ctl("status");
    EXPECT_THAT(text.out, HasSubstr("NOT connected to 127.0.0.1:"));
    EXPECT_THAT(text.out, HasSubstr(reason));
    EXPECT_EQ(d.terminate(), 0);
}

// The warm-up (startup_s 60 s) on the real clock would take a minute: 5 s here.
LeakdArgs with_short_warmup(LeakdArgs a) {
    a.extra.insert(a.extra.begin(), {"--set", "detector.startup_s=5"});
    return a;
}

TEST_F(MqttTlsRefused, AWrongPasswordIsRefusedLeakdRunsOnAndSaysWhy) {
    Leakd d(dir, with_short_warmup(secured(dir, pki, broker->port(), pki.ca,
                                           "mqtt.password=not the password", true)));
    refused_but_running(
        d,
        "MQTT: cannot connect to 127.0.0.1:" + std::to_string(broker->port()) +
            " (refused: Connection Refused: not authorised. (check mqtt.username '" + user +
            "' and its password, and the broker's ACL))",
        "not authorised");
    // The broker saw the attempts, again and again: leakd keeps trying.
    const std::string blog = read_text(broker->log);
    std::size_t n = 0;
    for (auto p = blog.find("not authorised"); p != std::string::npos;
         p = blog.find("not authorised", p + 1))
        ++n;
    EXPECT_GE(n, 5u) << blog;
}

TEST_F(MqttTlsRefused, ACaThatDidNotSignTheBrokerIsATlsErrorLeakdRunsOn) {
    Leakd d(dir, with_short_warmup(secured(dir, pki, broker->port(), pki.other_ca,
                                           "mqtt.password=" + password, true)));
    refused_but_running(d,
                        "MQTT: cannot connect to 127.0.0.1:" + std::to_string(broker->port()) +
                            " (TLS error: error:0A000086:SSL routines::certificate verify "
                            "failed; the broker's certificate is not signed by "
                            "mqtt.tls.ca_file (" +
                            pki.other_ca + ") or does not name 127.0.0.1)",
                        "certificate verify failed");
    // Not one CONNECT got through to the broker.
    EXPECT_THAT(read_text(broker->log), testing::Not(HasSubstr("as leakd-north-main-2")));
}

TEST(MqttTlsCheckConfig, AnUnreadablePasswordFileStopsLeakdNamingTheFile) {
    TempDir dir;
    const std::string missing = dir / "no-such-password";
    const auto r =
        sh(std::string(LEAKD_BIN) + " --check-config " + leakd::hil::source_dir +
           "/config/prototype-sim.yaml --set mqtt.enabled=true --set mqtt.site=s " +
           "--set mqtt.pipeline=p --set mqtt.username=u --set mqtt.password_file=" + missing +
           " 2>&1");
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_THAT(r.out, HasSubstr("mqtt.password_file: cannot read '" + missing +
                                 "': No such file or directory"));
}

}  // namespace
