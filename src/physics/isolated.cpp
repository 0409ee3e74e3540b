// run_lift_test in a forked child: ODE can abort() from paths that bypass its error
// handlers (the facts file saw dWorldStep do so on millimetre objects), and an abort must
// not take the caller down. The child sends its result back as JSON through a pipe.
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <string>

#include "physics/ode_scene.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/physics/lift_json.hpp"

namespace tg::physics {
namespace {

bool write_all(int fd, const std::string& s) {
  std::size_t done = 0;
  while (done < s.size()) {
    const ssize_t w = ::write(fd, s.data() + done, s.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    done += static_cast<std::size_t>(w);
  }
  return true;
}

}  // namespace

LiftResult run_lift_test_isolated(const hand::HandModel& hand, const LiftObject& object, const Pose& T_world_palm,
                                  const hand::HandState& state, const LiftOptions& options) {
  detail::check_inputs(hand, object, state, options);
  const auto start = std::chrono::steady_clock::now();
  int fds[2];
  if (::pipe(fds) != 0) throw Error(std::string("lift test: pipe() failed: ") + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw Error(std::string("lift test: fork() failed: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::close(fds[0]);
    int code = 0;
    try {
      const LiftResult r = run_lift_test(hand, object, T_world_palm, state, options);
      code = write_all(fds[1], to_json(r, true).dump()) ? 0 : 3;
    } catch (...) {
      code = 4;
    }
    ::close(fds[1]);
    ::_exit(code);  // no atexit handlers or destructors of the parent's objects
  }
  ::close(fds[1]);
  std::string text;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    text.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int wstatus = 0;
  while (::waitpid(pid, &wstatus, 0) < 0 && errno == EINTR) {
  }
  LiftResult r;
  if (WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0) {
    try {
      r = lift_result_from_json(nlohmann::json::parse(text));
    } catch (const std::exception& e) {
      r.status = LiftStatus::crashed;
      r.message = std::string("the lift-test process sent an unreadable result: ") + e.what();
    }
  } else {
    r.status = LiftStatus::crashed;
    r.message = WIFSIGNALED(wstatus)
                    ? "the lift-test process died from signal " + std::to_string(WTERMSIG(wstatus)) + " (" +
                          strsignal(WTERMSIG(wstatus)) + ")"
                    : "the lift-test process exited with code " + std::to_string(WEXITSTATUS(wstatus));
  }
  if (r.status == LiftStatus::crashed) {
    r.score = 0;
    r.fell = true;
    r.end_reason = LiftEnd::stopped;
  }
  r.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace tg::physics
