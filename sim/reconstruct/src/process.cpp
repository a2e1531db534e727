#include "saflip/sim/reconstruct/process.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

namespace saflip::sim {

ProcessResult run_process(const std::vector<std::string>& argv, const std::string& log_path,
                          const std::function<void(const std::string&)>& on_line, std::string& error) {
  ProcessResult r;
  if (argv.empty()) {
    error = "no program to run";
    return r;
  }
  std::ofstream log(log_path, std::ios::app);
  if (!log) {
    error = log_path + ": cannot write the log";
    return r;
  }
  log << "$";
  for (const auto& a : argv) {
    log << " " << a;
  }
  log << "\n";
  log.flush();
  int pipe_fd[2];
  if (pipe(pipe_fd) != 0) {
    error = std::string("pipe: ") + std::strerror(errno);
    return r;
  }
  // An exec failure is reported through a close-on-exec pipe: it stays empty when exec works.
  int exec_fd[2];
  if (pipe2(exec_fd, O_CLOEXEC) != 0) {
    error = std::string("pipe: ") + std::strerror(errno);
    close(pipe_fd[0]);
    close(pipe_fd[1]);
    return r;
  }
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const auto& a : argv) {
    args.push_back(const_cast<char*>(a.c_str()));  // execvp's signature; it does not write
  }
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) {
    error = std::string("fork: ") + std::strerror(errno);
    return r;
  }
  if (pid == 0) {
    const int null_fd = open("/dev/null", O_RDONLY);
    if (null_fd >= 0) {
      dup2(null_fd, STDIN_FILENO);
    }
    dup2(pipe_fd[1], STDOUT_FILENO);
    dup2(pipe_fd[1], STDERR_FILENO);
    close(pipe_fd[0]);
    close(exec_fd[0]);
    execvp(args[0], args.data());
    const int e = errno;
    (void)!write(exec_fd[1], &e, sizeof e);
    _exit(127);
  }
  close(pipe_fd[1]);
  close(exec_fd[1]);
  std::string pending;
  char buf[4096];
  for (;;) {
    const ssize_t n = read(pipe_fd[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n <= 0) {
      break;
    }
    log.write(buf, n);
    log.flush();  // a stage runs for minutes: its log is readable (tail -f) while it runs, not at its end
    pending.append(buf, static_cast<std::size_t>(n));
    std::size_t nl = 0;
    while ((nl = pending.find_first_of("\r\n")) != std::string::npos) {
      if (nl > 0 && on_line) {
        on_line(pending.substr(0, nl));
      }
      pending.erase(0, nl + 1);
    }
  }
  close(pipe_fd[0]);
  log.flush();
  int exec_errno = 0;
  const bool exec_failed = read(exec_fd[0], &exec_errno, sizeof exec_errno) == static_cast<ssize_t>(sizeof exec_errno);
  close(exec_fd[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (exec_failed) {
    error = argv[0] + ": cannot run it: " + std::strerror(exec_errno);
    return r;
  }
  r.started = true;
  if (WIFEXITED(status)) {
    r.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    r.signal = WTERMSIG(status);
  }
  return r;
}

}  // namespace saflip::sim
