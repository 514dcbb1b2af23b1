#include "server_process.h"

#include <algorithm>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace glserve::testing {

namespace {

// A log file per server started by this test process.
std::string nextLogPath() {
    static std::atomic<int> started{0};
    return std::string(GLSERVE_TEST_OUTPUT_DIR) + "/server-" + std::to_string(::getpid()) + "-" + std::to_string(++started) +
           ".log";
}

}  // namespace

int spawnGlserve(const std::vector<std::string>& arguments, const std::vector<std::string>& environment,
                 const std::string& logPath) {
    // GLSERVE_TEST_BINARY runs the suites against another build (an older one, to see a test go red).
    const char* other = std::getenv("GLSERVE_TEST_BINARY");
    std::vector<std::string> args = {other && *other ? other : GLSERVE_BINARY};
    args.insert(args.end(), arguments.begin(), arguments.end());
    return spawnProcess(args, environment, logPath);
}

int spawnProcess(std::vector<std::string> args, std::vector<std::string> env, const std::string& logPath) {
    ::mkdir(GLSERVE_TEST_OUTPUT_DIR, 0755);
    const int pid = ::fork();
    if (pid == 0) {
        const int log = ::open(logPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        ::dup2(log, STDERR_FILENO);
        ::dup2(log, STDOUT_FILENO);
        for (auto& e : env) ::putenv(e.data());
        std::vector<char*> argv;
        for (auto& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        ::execv(argv[0], argv.data());
        ::_exit(127);
    }
    return pid;
}

int freeLoopbackPort() {
    const int s = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(s, reinterpret_cast<sockaddr*>(&address), sizeof address);
    socklen_t length = sizeof address;
    ::getsockname(s, reinterpret_cast<sockaddr*>(&address), &length);
    ::close(s);
    return ntohs(address.sin_port);
}

std::string readFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream out;
    out << in.rdbuf();
    return out.str();
}

int portFromLog(const std::string& log) {
    // The server's "listening on HOST port N" line, written once the socket is bound.
    const std::string marker = " port ";
    const auto line = log.find("listening on ");
    if (line == std::string::npos) return 0;
    const auto at = log.find(marker, line);
    const auto end = log.find('\n', line);
    // Only a whole line: read while the server writes it, "port 44377" may show as "port 44".
    if (at == std::string::npos || end == std::string::npos || at > end) return 0;
    return std::atoi(log.c_str() + at + marker.size());
}

ServerProcess::ServerProcess(std::vector<std::string> flags, std::vector<std::string> environment) {
    // Port 0: the server binds a free port itself, so no other process can take it in between.
    logPath_ = nextLogPath();
    // Emptied here, before the child opens it: a log of the same name left by
    // an earlier run (test pids are reused) would otherwise be read first, and
    // its dead server's port probed for 30 s.
    std::ofstream(logPath_, std::ios::trunc);
    std::vector<std::string> args = {"serve", "--port", "0"};
    // One store for the suites that name none: its bake cache spares each
    // start the sample models' bake (tests of uploads give their own).
    if (std::find_if(flags.begin(), flags.end(), [](const std::string& f) { return f.rfind("--store", 0) == 0; }) == flags.end())
        args.insert(args.end(), {"--store", GLSERVE_TEST_OUTPUT_DIR "/store"});
    args.insert(args.end(), flags.begin(), flags.end());
    pid_ = spawnGlserve(args, environment, logPath_);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < deadline) {
        int status = 0;
        if (::waitpid(pid_, &status, WNOHANG) == pid_) {
            pid_ = -1;
            const std::string how = WIFSIGNALED(status) ? "killed by signal " + std::to_string(WTERMSIG(status))
                                                        : "exit status " + std::to_string(WEXITSTATUS(status));
            throw std::runtime_error("glserve exited during start-up (" + how + "):\n" + log());
        }
        if (port_ == 0) port_ = portFromLog(log());
        if (port_ != 0) {
            httplib::Client probe = client();
            probe.set_connection_timeout(0, 200000);
            // A probe that gets no answer tries again on a new connection
            // rather than spending the whole start-up deadline on one.
            probe.set_read_timeout(2, 0);
            if (auto res = probe.Get("/healthz"); res && res->status == 200) return;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    // The destructor does not run for a constructor that throws: stop the server here, or it outlives the test.
    const std::string startLog = log();
    terminate();
    throw std::runtime_error("glserve did not answer /healthz within 60 s:\n" + startLog);
}

ServerProcess::~ServerProcess() {
    if (pid_ > 0) terminate();
}

bool ServerProcess::alive() {
    if (pid_ <= 0) return false;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return false;
    }
    return true;
}

httplib::Client ServerProcess::client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(30, 0);
    return c;
}

int ServerProcess::terminate() {
    if (pid_ <= 0) return -1;
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string ServerProcess::log() const {
    std::ifstream in(logPath_);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

}  // namespace glserve::testing
