// An external subject of the differential engine: a program that answers eval request lines
// for one op (docs/subjects.md). The subject is started once and fed requests through its
// standard input; its standard output gives one answer line per request, in order. Nothing
// the program does (crashing, hanging, printing garbage, closing its input) can crash or hang
// the caller: each such event becomes a failure of the request it happened on, the program
// is restarted, and the other requests are sent again.
#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <string>
#include <sys/types.h>
#include <vector>

#include <nlohmann/json.hpp>

namespace sightline {

struct SubjectOptions {
  std::string command;  // run through /bin/sh -c, so it may carry arguments and redirections
  std::string name;     // the subject's row name in tables and summaries
  int timeout_ms = 10000;          // per request, from the moment the subject could start on it
  int startup_timeout_ms = 30000;  // extra time for the first answer after each (re)start
  std::size_t window = 64;         // requests written ahead of the answers (pipelining)
};

// What became of one request.
enum class SubjectOutcome {
  answered,    // a JSON object came back (its shape is the op's judge's business)
  crash,       // the program exited or closed its output before answering
  timeout,     // no answer within the timeout; the program was killed
  bad_answer,  // the line was not a JSON object
};

struct SubjectReply {
  SubjectOutcome outcome = SubjectOutcome::answered;
  nlohmann::json answer;  // the parsed line when answered
  std::string detail;     // for failures: what happened (exit status, the bad line, stderr's tail)
};

// Anything a campaign can judge like a kernel: it answers eval requests for one op, one reply
// per request, in order. An external program (Subject) or a C++ callable (CallableSubject,
// behind sightline::fuzz::check).
class AnswerSource {
 public:
  virtual ~AnswerSource() = default;
  virtual const std::string& name() const = 0;
  virtual std::vector<SubjectReply> answer(const std::vector<nlohmann::json>& requests) = 0;
};

class Subject final : public AnswerSource {
 public:
  explicit Subject(SubjectOptions options);
  ~Subject();
  Subject(const Subject&) = delete;
  Subject& operator=(const Subject&) = delete;

  const SubjectOptions& options() const { return options_; }
  const std::string& name() const override { return options_.name; }
  std::vector<SubjectReply> answer(const std::vector<nlohmann::json>& requests) override;

  // Sends each request (one JSON text, no newline) and returns one reply per request, in
  // order. Throws Error(io_error) only when the program cannot be started at all, or exits
  // three times in a row without ever having answered anything (a broken command, not a
  // finding; a program that answered once is one whose crashes are findings: a library that
  // crashes on a quarter of the cases crashes three times in a row now and then).
  std::vector<SubjectReply> ask(const std::vector<std::string>& requests);

  // How often the program was (re)started, for the campaign's log.
  std::size_t starts() const { return starts_; }

 private:
  void start();
  void stop();
  // Runs requests [first, end) through the live program until one fails; returns the index
  // of the first request without a reply (end when all have one).
  std::size_t run_until_failure(const std::vector<std::string>& requests, std::size_t first,
                                std::vector<SubjectReply>& replies);

  SubjectOptions options_;
  pid_t pid_ = -1;
  int to_child_ = -1, from_child_ = -1, child_err_ = -1;
  bool answered_since_start_ = false, ever_answered_ = false;
  std::string out_buffer_, err_tail_;
  std::size_t starts_ = 0, silent_deaths_ = 0;
};

// A C++ function as a subject: it gets the request object and returns the answer object.
// An exception it throws is that request's subject-crash, with the exception's message.
class CallableSubject final : public AnswerSource {
 public:
  using Function = std::function<nlohmann::json(const nlohmann::json& request)>;
  CallableSubject(std::string name, Function f) : name_(std::move(name)), f_(std::move(f)) {}
  const std::string& name() const override { return name_; }
  std::vector<SubjectReply> answer(const std::vector<nlohmann::json>& requests) override;

 private:
  std::string name_;
  Function f_;
};

}  // namespace sightline
