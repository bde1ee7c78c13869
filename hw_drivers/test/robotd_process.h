// Test support: ladder-robotd as a child process on a free pair of loopback ports, with its log in
// a file. Killed (SIGTERM, then SIGKILL) when the object goes away.
#ifndef LADDER_HW_DRIVERS_TEST_ROBOTD_PROCESS_H_
#define LADDER_HW_DRIVERS_TEST_ROBOTD_PROCESS_H_

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "tcp.h"

namespace ladder::testing {

class RobotdProcess {
 public:
  /// Starts `robotd` with `flags` (no --port: a free pair is chosen, from a start derived from the
  /// process id so that parallel tests rarely meet) and waits until it serves.
  RobotdProcess(const std::string& robotd, const std::vector<std::string>& flags,
                const std::string& log_path)
      : log_path_(log_path) {
    uint16_t port = static_cast<uint16_t>(22000 + (getpid() * 13) % 30000);
    for (int attempt = 0; attempt < 50; ++attempt, port = static_cast<uint16_t>(port + 2)) {
      try {
        link::Listener a(port), b(static_cast<uint16_t>(port + 1));
      } catch (const link::LinkError&) {
        continue;
      }
      if (Start(robotd, flags, port)) {
        port_ = port;
        return;
      }
    }
    throw std::runtime_error("could not start " + robotd + " on any port; see " + log_path_);
  }
  ~RobotdProcess() { Kill(SIGTERM); }
  RobotdProcess(const RobotdProcess&) = delete;
  RobotdProcess& operator=(const RobotdProcess&) = delete;

  uint16_t port() const { return port_; }
  std::string EndpointA() const { return "127.0.0.1:" + std::to_string(port_); }
  std::string EndpointB() const { return "127.0.0.1:" + std::to_string(port_ + 1); }
  std::string Log() const {
    std::ifstream in(log_path_);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  /// Sends `signal` and reaps the process; returns its exit status as waitpid gives it.
  int Kill(int signal) {
    if (pid_ <= 0) return status_;
    ::kill(pid_, signal);
    for (int i = 0; i < 300; ++i) {
      if (::waitpid(pid_, &status_, WNOHANG) == pid_) {
        pid_ = -1;
        return status_;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, &status_, 0);
    pid_ = -1;
    return status_;
  }

 private:
  bool Start(const std::string& robotd, const std::vector<std::string>& flags, uint16_t port) {
    std::vector<std::string> args = {robotd, "--port", std::to_string(port)};
    args.insert(args.end(), flags.begin(), flags.end());
    // A log left by an earlier process (an earlier attempt, or a repeated test) must not be read
    // as this one's "serving" line before the child truncates it.
    ::unlink(log_path_.c_str());
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
      const int fd = ::open(log_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        ::dup2(fd, 2);
        ::close(fd);
      }
      std::vector<char*> argv;
      argv.reserve(args.size() + 1);
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    pid_ = pid;
    for (int i = 0; i < 500; ++i) {
      if (Log().find("serving robot A") != std::string::npos) return true;
      if (::waitpid(pid_, &status_, WNOHANG) == pid_) {  // exited: the port was taken after all
        pid_ = -1;
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    Kill(SIGKILL);
    return false;
  }

  std::string log_path_;
  pid_t pid_ = -1;
  int status_ = 0;
  uint16_t port_ = 0;
};

}  // namespace ladder::testing

#endif  // LADDER_HW_DRIVERS_TEST_ROBOTD_PROCESS_H_
