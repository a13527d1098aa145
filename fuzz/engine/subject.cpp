#include <sightline/fuzz/engine/subject.hpp>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <utility>

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <sightline/predicates/error.hpp>

extern char** environ;

namespace sightline {

namespace {

using Clock = std::chrono::steady_clock;

constexpr std::size_t kStderrTail = 2000;  // bytes of the subject's stderr kept for messages
constexpr std::size_t kMaxAnswerBytes = std::size_t(64) << 20;  // as eval's longest request

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

std::string describe_status(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("killed by signal ") + ::strsignal(WTERMSIG(status));
  return "stopped";
}

}  // namespace

Subject::Subject(SubjectOptions options) : options_(std::move(options)) {
  if (options_.command.empty()) throw Error(ErrorCode::bad_argument, "a subject needs a command");
  if (options_.timeout_ms <= 0) throw Error(ErrorCode::bad_argument, "a subject's timeout must be positive");
  options_.window = std::max<std::size_t>(1, options_.window);
  if (options_.name.empty()) options_.name = options_.command;
}

Subject::~Subject() { stop(); }

void Subject::start() {
  // A write to a subject that has died must be an EPIPE error here, not a SIGPIPE that
  // kills the whole campaign; the child gets the default disposition back below.
  std::signal(SIGPIPE, SIG_IGN);
  int in[2], out[2], err[2];
  if (::pipe2(in, O_CLOEXEC) != 0) throw Error(ErrorCode::io_error, "cannot create a pipe for subject " + options_.name);
  if (::pipe2(out, O_CLOEXEC) != 0 || ::pipe2(err, O_CLOEXEC) != 0) {
    ::close(in[0]), ::close(in[1]);
    throw Error(ErrorCode::io_error, "cannot create a pipe for subject " + options_.name);
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in[0], 0);
  posix_spawn_file_actions_adddup2(&actions, out[1], 1);
  posix_spawn_file_actions_adddup2(&actions, err[1], 2);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGPIPE);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setpgroup(&attr, 0);  // its own process group: a kill reaches the shell's children too
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETPGROUP);
  std::string sh = "/bin/sh", dash_c = "-c", command = options_.command;
  char* argv[] = {sh.data(), dash_c.data(), command.data(), nullptr};
  const int rc = ::posix_spawn(&pid_, "/bin/sh", &actions, &attr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  ::close(in[0]), ::close(out[1]), ::close(err[1]);
  to_child_ = in[1], from_child_ = out[0], child_err_ = err[0];
  if (rc != 0) {
    pid_ = -1;
    stop();
    throw Error(ErrorCode::io_error, "cannot start subject " + options_.name + ": " + std::strerror(rc));
  }
  ::fcntl(to_child_, F_SETFL, ::fcntl(to_child_, F_GETFL) | O_NONBLOCK);
  ++starts_;
  answered_since_start_ = false;
  out_buffer_.clear();
  err_tail_.clear();
}

// Ends the program (if it has not ended) and returns how it ended.
void Subject::stop() {
  if (pid_ > 0) {
    ::kill(-pid_, SIGKILL);
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
  pid_ = -1;
  close_fd(to_child_), close_fd(from_child_), close_fd(child_err_);
}

std::size_t Subject::run_until_failure(const std::vector<std::string>& requests, std::size_t first,
                                       std::vector<SubjectReply>& replies) {
  if (pid_ < 0) start();
  const std::size_t end = requests.size();
  std::size_t next_write = first, next_answer = first;
  std::string pending;  // request lines written only in part
  std::size_t pending_at = 0;
  bool input_closed = false;
  auto deadline_from = [&](Clock::time_point t) {
    return t + std::chrono::milliseconds(options_.timeout_ms + (answered_since_start_ ? 0 : options_.startup_timeout_ms));
  };
  Clock::time_point deadline = deadline_from(Clock::now());
  auto fail = [&](SubjectOutcome outcome, std::string detail) {
    if (!err_tail_.empty()) detail += "; its stderr ended with: " + err_tail_;
    replies[next_answer] = {outcome, nullptr, std::move(detail)};
    if (outcome == SubjectOutcome::crash && !answered_since_start_) ++silent_deaths_;
    stop();
    return next_answer + 1;
  };
  while (next_answer < end) {
    while (!input_closed && pending_at == pending.size() && next_write < end && next_write - next_answer < options_.window) {
      pending = requests[next_write++] + "\n";
      pending_at = 0;
    }
    pollfd fds[3] = {{from_child_, POLLIN, 0}, {child_err_, POLLIN, 0}, {to_child_, POLLOUT, 0}};
    const nfds_t count = (!input_closed && pending_at < pending.size()) ? 3 : 2;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) return fail(SubjectOutcome::timeout, "no answer within " + std::to_string(options_.timeout_ms) + " ms");
    const int ready = ::poll(fds, count, static_cast<int>(std::min<long long>(left, 1000)));
    if (ready < 0 && errno != EINTR) return fail(SubjectOutcome::crash, std::string("poll failed: ") + std::strerror(errno));
    if (ready <= 0) continue;
    if (count == 3 && (fds[2].revents & (POLLOUT | POLLERR | POLLHUP))) {
      const ssize_t n = ::write(to_child_, pending.data() + pending_at, pending.size() - pending_at);
      if (n > 0) pending_at += static_cast<std::size_t>(n);
      else if (n < 0 && errno != EAGAIN && errno != EINTR) input_closed = true;  // it closed its input: read what it says
    }
    if (child_err_ >= 0 && (fds[1].revents & (POLLIN | POLLHUP))) {
      char buf[4096];
      const ssize_t n = ::read(child_err_, buf, sizeof buf);
      if (n <= 0) close_fd(child_err_);
      else {
        err_tail_.append(buf, static_cast<std::size_t>(n));
        if (err_tail_.size() > kStderrTail) err_tail_.erase(0, err_tail_.size() - kStderrTail);
      }
    }
    if (fds[0].revents & (POLLIN | POLLHUP | POLLERR)) {
      char buf[65536];
      const ssize_t n = ::read(from_child_, buf, sizeof buf);
      if (n < 0 && (errno == EAGAIN || errno == EINTR)) continue;
      if (n <= 0) {
        int status = 0;
        std::string how = "closed its output";
        for (int i = 0; i < 100; ++i) {  // up to 100 ms for it to exit on its own, to say how it ended
          if (::waitpid(pid_, &status, WNOHANG) == pid_) {
            how = describe_status(status);
            pid_ = -1;
            break;
          }
          ::usleep(1000);
        }
        return fail(SubjectOutcome::crash, how + " before answering");
      }
      out_buffer_.append(buf, static_cast<std::size_t>(n));
      std::size_t line_start = 0;
      for (std::size_t nl; next_answer < end && (nl = out_buffer_.find('\n', line_start)) != std::string::npos; line_start = nl + 1) {
        nlohmann::json answer = nlohmann::json::parse(out_buffer_.begin() + static_cast<std::ptrdiff_t>(line_start),
                                                      out_buffer_.begin() + static_cast<std::ptrdiff_t>(nl), nullptr, false);
        if (answer.is_discarded() || !answer.is_object()) {
          // Later lines may no longer match their requests: restart on a clean stream.
          std::string line = out_buffer_.substr(line_start, std::min<std::size_t>(nl - line_start, 200));
          answered_since_start_ = true;
          silent_deaths_ = 0;
          return fail(SubjectOutcome::bad_answer, "answered with a line that is not a JSON object: " + line);
        }
        replies[next_answer++] = {SubjectOutcome::answered, std::move(answer), {}};
        answered_since_start_ = ever_answered_ = true;
        silent_deaths_ = 0;
        deadline = deadline_from(Clock::now());
      }
      out_buffer_.erase(0, line_start);
      if (out_buffer_.size() > kMaxAnswerBytes) return fail(SubjectOutcome::bad_answer, "answered with a line longer than 64 MiB");
    }
  }
  return end;
}

std::vector<SubjectReply> Subject::ask(const std::vector<std::string>& requests) {
  std::vector<SubjectReply> replies(requests.size());
  for (std::size_t i = 0; i < requests.size();) {
    i = run_until_failure(requests, i, replies);
    if (silent_deaths_ >= 3 && !ever_answered_)
      throw Error(ErrorCode::io_error, "subject " + options_.name + " exited three times without ever answering: " +
                                           replies[i - 1].detail);
  }
  return replies;
}

std::vector<SubjectReply> Subject::answer(const std::vector<nlohmann::json>& requests) {
  std::vector<std::string> lines;
  lines.reserve(requests.size());
  for (const auto& r : requests) lines.push_back(r.dump());
  return ask(lines);
}

std::vector<SubjectReply> CallableSubject::answer(const std::vector<nlohmann::json>& requests) {
  std::vector<SubjectReply> replies(requests.size());
  for (std::size_t i = 0; i < requests.size(); ++i) {
    try {
      replies[i].answer = f_(requests[i]);
      if (!replies[i].answer.is_object()) replies[i] = {SubjectOutcome::bad_answer, nullptr, "the function returned a JSON value that is not an object"};
    } catch (const std::exception& e) {
      replies[i] = {SubjectOutcome::crash, nullptr, std::string("the function threw: ") + e.what()};
    } catch (...) {
      replies[i] = {SubjectOutcome::crash, nullptr, "the function threw a non-standard exception"};
    }
  }
  return replies;
}

}  // namespace sightline
