#pragma once
// The Modbus TCP server of docs/scada.md, in its own thread: one poll over the listening socket,
// the clients and a wake-up eventfd; every socket non-blocking. It reads each client's frames
// itself (an MBAP header announces the length: a partial frame just waits in that client's
// buffer, never blocking the others, and a bad header closes the connection) and lets libmodbus
// answer them from the published register image. A coil write becomes a Command that the
// supervisor thread takes (command_fd() is readable then) and answers with a Verdict; the
// client waits for it, the others do not. Beyond max_clients a connection is accepted and
// closed at once; one without a complete request for idle_timeout_s is closed.
//
// Not on the real-time path: the supervisor publishes a copy of the image under a mutex that
// only this thread shares with it; this thread never logs (its notes are taken by the sink).

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <sys/socket.h>
#include <thread>
#include <vector>

#include "leakd/config/modbus_config.hpp"
#include "leakd/daemon/modbus_register_map.hpp"

namespace leakd::daemon {

class ModbusServer {
  public:
    enum class CommandKind : std::uint8_t { ack, rearm, valve_open, valve_close };
    /// A coil write, for the supervisor to check and execute.
    struct Command {
        std::uint64_t token = 0;
        sockaddr_storage peer{};
        CommandKind kind = CommandKind::ack;
        std::uint8_t output = 0;  ///< valve_open, valve_close
    };
    /// How a command ended: the reply, or the exception (docs/scada.md "Exceptions").
    enum class Verdict : std::uint8_t { done, not_permitted, invalid, refused };
    static constexpr std::uint8_t exception_for(Verdict v) {
        switch (v) {
            case Verdict::not_permitted:
                return 0x01;  // ILLEGAL FUNCTION: this client may not write coils
            case Verdict::invalid:
                return 0x02;  // ILLEGAL DATA ADDRESS
            case Verdict::refused:
            case Verdict::done:
                break;
        }
        return 0x04;  // SERVER DEVICE FAILURE: the loop refused it (or busy)
    }
    /// What happened, for the log (taken by the supervisor thread).
    struct Note {
        bool warning = false;
        std::string text;
    };

    /// `valve_count`: the outputs driven (the valve coils beyond are illegal addresses);
    /// `stale_after_s`: wall time after which the image is flagged stale.
    ModbusServer(const common::ModbusConfig& config, std::size_t valve_count, double stale_after_s);
    ~ModbusServer();
    ModbusServer(const ModbusServer&) = delete;
    ModbusServer& operator=(const ModbusServer&) = delete;

    /// Binds and listens, then starts the thread; throws std::runtime_error naming the
    /// address when the socket cannot be bound.
    void start();
    /// Stops the thread and closes every connection (idempotent).
    void stop();
    [[nodiscard]] int port() const { return port_; }

    /// The supervisor's side: the image of the newest cycle and the monotonic wall time it
    /// arrived at; the commands waiting (command_fd() readable); the verdicts.
    void publish(const modbus_map::Image& image, double wall_s);
    [[nodiscard]] int command_fd() const { return command_fd_; }
    std::vector<Command> take_commands();
    void answer(std::uint64_t token, Verdict v);
    std::vector<Note> take_notes();
    [[nodiscard]] std::size_t clients() const { return client_count_.load(); }

  private:
    struct Client;
    void run();
    void accept_all(double now);
    void read_client(Client& c, double now);
    void process_frames(Client& c, double now);
    void handle_frame(Client& c, const std::uint8_t* req, std::size_t n);
    void coil_write(Client& c, const std::uint8_t* req, std::size_t n, std::uint16_t address,
                    bool on);
    void reply(Client& c, const std::uint8_t* req, std::size_t n);
    void reply_exception(Client& c, const std::uint8_t* req, std::uint8_t code);
    void apply_verdicts(double now);
    void close_client(Client& c, const std::string& why, bool warning);
    void note(bool warning, std::string text);
    void wake(int fd);

    common::ModbusConfig config_;
    std::size_t valve_count_;
    double stale_after_s_;
    int listen_fd_ = -1;
    int wake_fd_ = -1;     ///< the supervisor and stop() wake the server thread
    int command_fd_ = -1;  ///< the server thread wakes the supervisor
    int port_ = 0;
    std::thread thread_;
    std::atomic<bool> stopping_{false};
    std::atomic<std::size_t> client_count_{0};

    // The server thread's own.
    struct Libmodbus;
    std::unique_ptr<Libmodbus> mb_;
    std::vector<std::unique_ptr<Client>> clients_;
    std::uint64_t next_client_ = 1;
    std::uint64_t next_token_ = 1;
    double accept_paused_until_ = 0.0;  ///< out of descriptors: accepting waits till then

    // Shared with the supervisor thread, under mutex_.
    std::mutex mutex_;
    modbus_map::Image image_{};
    double image_wall_s_ = -1.0;  ///< < 0: no cycle yet
    std::vector<Command> commands_;
    std::vector<std::pair<std::uint64_t, Verdict>> verdicts_;
    std::vector<Note> notes_;
    std::uint64_t notes_dropped_ = 0;
};

}  // namespace leakd::daemon
