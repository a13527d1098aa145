// fuzz/engine/subject.cpp: whatever an external subject does, every request gets a reply
// that says what happened, in order, and the other requests still get their answers.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <sightline/fuzz/engine/subject.hpp>
#include <sightline/predicates/error.hpp>

namespace sightline {
namespace {

// A shell subject that answers {"ok": true, "echo": REQUEST} and misbehaves on requests
// that contain a trigger word.
SubjectOptions shell_subject(const std::string& misbehaviour) {
  SubjectOptions o;
  o.command = "while IFS= read -r l; do case \"$l\" in " + misbehaviour +
              " esac; printf '{\"ok\":true,\"echo\":%s}\\n' \"$l\"; done";
  o.name = "shell";
  o.timeout_ms = 300;
  o.startup_timeout_ms = 2000;
  return o;
}

std::vector<std::string> requests(const std::vector<std::string>& words) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < words.size(); ++i) out.push_back("{\"i\":" + std::to_string(i) + ",\"w\":\"" + words[i] + "\"}");
  return out;
}

// Every reply but the one at `bad` is the answer to its own request.
void expect_answers_in_order(const std::vector<SubjectReply>& replies, std::size_t bad) {
  for (std::size_t i = 0; i < replies.size(); ++i) {
    if (i == bad) continue;
    ASSERT_EQ(replies[i].outcome, SubjectOutcome::answered) << i << ": " << replies[i].detail;
    EXPECT_EQ(replies[i].answer.at("echo").at("i").get<std::size_t>(), i);
  }
}

std::vector<std::string> many_with(const std::string& word, std::size_t at, std::size_t n) {
  std::vector<std::string> words(n, "fine");
  words[at] = word;
  return requests(words);
}

TEST(Subject, AnswersComeBackInOrderThroughAWindowOfRequests) {
  SubjectOptions o = shell_subject("");
  o.window = 8;
  Subject s(o);
  const auto replies = s.ask(requests(std::vector<std::string>(200, "fine")));
  ASSERT_EQ(replies.size(), 200u);
  expect_answers_in_order(replies, replies.size());
  EXPECT_EQ(s.starts(), 1u);
}

TEST(Subject, ACrashFailsTheRequestItHappenedOnAndTheRestGoOn) {
  Subject s(shell_subject("*boom*) kill -KILL $$;;"));
  const auto replies = s.ask(many_with("boom", 5, 20));
  EXPECT_EQ(replies[5].outcome, SubjectOutcome::crash);
  EXPECT_NE(replies[5].detail.find("killed by signal"), std::string::npos) << replies[5].detail;
  expect_answers_in_order(replies, 5);
  EXPECT_EQ(s.starts(), 2u);
}

TEST(Subject, AHangTimesOutAndIsKilled) {
  Subject s(shell_subject("*hang*) sleep 100;;"));
  const auto replies = s.ask(many_with("hang", 3, 10));
  EXPECT_EQ(replies[3].outcome, SubjectOutcome::timeout);
  expect_answers_in_order(replies, 3);
}

TEST(Subject, ALineThatIsNotJsonIsABadAnswer) {
  Subject s(shell_subject("*junk*) echo 'hello, world'; continue;;"));
  const auto replies = s.ask(many_with("junk", 7, 12));
  EXPECT_EQ(replies[7].outcome, SubjectOutcome::bad_answer);
  EXPECT_NE(replies[7].detail.find("hello, world"), std::string::npos) << replies[7].detail;
  expect_answers_in_order(replies, 7);
}

TEST(Subject, StartUpDoesNotCountAgainstTheTimeout) {
  SubjectOptions o = shell_subject("");
  o.command = "sleep 0.6; " + o.command;
  o.timeout_ms = 100;
  Subject s(o);
  const auto replies = s.ask(requests({"a", "b"}));
  expect_answers_in_order(replies, replies.size());
}

TEST(Subject, ACommandThatNeverAnswersIsAnErrorNotAnEndlessRestart) {
  SubjectOptions o;
  o.command = "/nonexistent/subject-program";
  Subject s(o);
  try {
    s.ask(requests({"a", "b", "c", "d"}));
    FAIL() << "a subject that cannot run was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::io_error);
    EXPECT_NE(std::string(e.what()).find("not found"), std::string::npos) << e.what();
  }
}

// A library that crashes on many cases may crash on several in a row: once it has answered
// anything, its crashes are findings, each on its own request, not a broken command.
TEST(Subject, ASubjectThatAnsweredOnceMayCrashManyTimesInARow) {
  Subject s(shell_subject("*boom*) kill -KILL $$;;"));
  const auto replies = s.ask(requests({"fine", "boom", "boom", "boom", "boom", "fine"}));
  EXPECT_EQ(replies[0].outcome, SubjectOutcome::answered);
  for (std::size_t i = 1; i <= 4; ++i) EXPECT_EQ(replies[i].outcome, SubjectOutcome::crash) << i;
  EXPECT_EQ(replies[5].outcome, SubjectOutcome::answered);
  EXPECT_EQ(s.starts(), 5u);
}

TEST(Subject, BadOptionsAreErrors) {
  EXPECT_THROW(Subject(SubjectOptions{}), Error);
  SubjectOptions o = shell_subject("");
  o.timeout_ms = 0;
  EXPECT_THROW(Subject{o}, Error);
}

}  // namespace
}  // namespace sightline
