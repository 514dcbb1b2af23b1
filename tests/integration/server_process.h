// Starts the real `glserve serve` on a port it binds itself (--port 0) for a test, and stops it (SIGTERM) after.
#pragma once

#include <string>
#include <vector>

#include <httplib.h>

namespace glserve::testing {

class ServerProcess {
public:
    // Starts glserve with `flags` (after `serve --port 0`, and `--store` the
    // suites' shared one unless `flags` name one) and extra NAME=VALUE
    // `environment`, and waits until /healthz answers.
    explicit ServerProcess(std::vector<std::string> flags = {}, std::vector<std::string> environment = {});
    ~ServerProcess();
    ServerProcess(const ServerProcess&) = delete;
    ServerProcess& operator=(const ServerProcess&) = delete;

    int port() const { return port_; }
    int pid() const { return pid_; }
    httplib::Client client() const;
    // True while the process runs.
    bool alive();
    // Sends SIGTERM and returns the exit status (-1 if killed by a signal).
    int terminate();
    // What the server wrote on stderr so far (its log).
    std::string log() const;

private:
    int pid_ = -1;
    int port_ = 0;
    std::string logPath_;
};

// Starts the program `args[0]` (a path) with the rest as its arguments and
// `env` (NAME=VALUE) added to this process's environment, stdout and stderr into `logPath`; returns its pid.
int spawnProcess(std::vector<std::string> args, std::vector<std::string> env, const std::string& logPath);
// Starts GLSERVE_BINARY with `arguments`, stdout and stderr into `logPath`; returns its pid.
int spawnGlserve(const std::vector<std::string>& arguments, const std::vector<std::string>& environment,
                 const std::string& logPath);
// A loopback port free now (bound and released), for a program that takes its port from its
// command line or configuration (prism, nginx).
int freeLoopbackPort();
// A whole file's bytes ("" if it cannot be read).
std::string readFile(const std::string& path);

// The port of the server's "listening on HOST port N" log line; 0 before that line.
int portFromLog(const std::string& log);

}  // namespace glserve::testing
