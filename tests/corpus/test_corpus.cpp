// The bad-input corpus (tests/corpus/manifest.json, docs/fuzzing.md). Every case runs the
// built ppfc program (PPFC_CLI; under the ASan build the instrumented one) on one
// malformed or hostile input and checks that it is refused cleanly:
//   - it ends by exit() with a non-zero status (the manifest's `exit` if given), never
//     by a signal (a crash, an abort, a sanitizer report) nor by the timeout (a hang);
//   - stderr contains every `expect` substring (file name, place, problem) and no
//     sanitizer or std::terminate report;
//   - the folder it ran in, which holds the `--out` folder, is empty afterwards (no
//     output file, no *.tmp, not even an empty output folder).
// Big inputs (a million-row CSV, a huge URDF, ...) are generated here into the build tree
// (`generate`), never committed. `wrap` writes a small scenario or problem file naming a
// CSV case file as its path.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kCorpus = PPFC_CORPUS_DIR;
const fs::path kWork = PPFC_CORPUS_WORK;

struct Case {
  std::string name;
  std::string file;      // relative to tests/corpus, or the generated file's name
  std::string generate;  // generator name (file created in the build tree)
  std::string wrap;      // "ocp" or "scenario": a file naming {file} as the CSV path
  std::vector<std::string> args;
  std::vector<std::string> expect;
  std::vector<std::string> uses;  // corpus files the case file refers to
  std::optional<int> exit;
  double timeout = 300.0;       // seconds (ASan builds are slow on big inputs)
  std::size_t max_message = 0;  // 0: no limit on stderr's length
};

// How gtest shows a case in its messages (instead of the bytes of the struct).
void PrintTo(const Case& c, std::ostream* os) {
  *os << c.name;
}

std::string manifest_error;  // set when the manifest cannot be read

std::vector<Case> load_cases() {
  std::vector<Case> cases;
  try {
    std::ifstream in(kCorpus / "manifest.json");
    if (!in) throw std::runtime_error("cannot open " + (kCorpus / "manifest.json").string());
    const json m = json::parse(in);
    for (const json& c : m.at("cases")) {
      Case k;
      k.name = c.at("name").get<std::string>();
      k.file = c.value("file", std::string());
      k.generate = c.value("generate", std::string());
      k.wrap = c.value("wrap", std::string());
      k.args = c.at("args").get<std::vector<std::string>>();
      k.expect = c.at("expect").get<std::vector<std::string>>();
      k.uses = c.value("uses", std::vector<std::string>());
      if (c.contains("exit")) k.exit = c.at("exit").get<int>();
      k.timeout = c.value("timeout", k.timeout);
      k.max_message = c.value("max_message", std::size_t{0});
      cases.push_back(std::move(k));
    }
  } catch (const std::exception& e) {
    manifest_error = e.what();
  }
  return cases;
}

const std::vector<Case>& all_cases() {
  static const std::vector<Case> cases = load_cases();
  return cases;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// ---- generators of the big inputs ------------------------------------------------------

// 1e6 valid rows, the last one a copy of the one before: refused at the very end.
void generate_csv_million_rows(const fs::path& file) {
  std::FILE* f = std::fopen(file.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs("x,y,z,nx,ny,nz\n", f);
  constexpr int kRows = 1000000;
  for (int i = 0; i < kRows; ++i) {
    const int k = i == kRows - 1 ? i - 1 : i;
    std::fprintf(f, "%.17g,0,0.4,0,0,-1\n", 0.4 + 1e-7 * k);
  }
  std::fclose(f);
}

// One field of a million characters: the message must quote it shortened.
void generate_csv_long_field(const fs::path& file) {
  std::ofstream out(file, std::ios::binary);
  out << "x,y,z,nx,ny,nz\n0.45,0,0.4,0,0,-1\n" << std::string(1000000, '7') << "e,0,0.4,0,0,-1\n";
}

// A 20000-joint chain (about 5 MB) whose last joint has a zero axis.
void generate_urdf_huge_chain(const fs::path& file) {
  std::ofstream out(file, std::ios::binary);
  constexpr int kJoints = 20000;
  out << "<?xml version=\"1.0\"?>\n<robot name=\"huge\">\n";
  for (int i = 0; i <= kJoints; ++i) out << "  <link name=\"l" << i << "\"/>\n";
  for (int i = 0; i < kJoints; ++i) {
    out << "  <joint name=\"j" << i << "\" type=\"revolute\">\n    <parent link=\"l" << i
        << "\"/>\n    <child link=\"l" << i + 1
        << "\"/>\n    <origin xyz=\"0 0 0.001\" rpy=\"0 0 0\"/>\n    <axis xyz=\""
        << (i == kJoints - 1 ? "0 0 0" : "0 0 1")
        << "\"/>\n    <limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/>\n"
           "  </joint>\n";
  }
  out << "</robot>\n";
}

// Arrays nested 100000 deep where a cost term object is expected.
void generate_json_deep_nesting(const fs::path& file) {
  std::ofstream out(file, std::ios::binary);
  constexpr int kDepth = 100000;
  out << "{\"ocp\": {\"costs\": [" << std::string(kDepth, '[') << std::string(kDepth, ']')
      << "]}}\n";
}

// A scenario whose text is 100000 unknown keys: the first one is reported.
void generate_json_many_keys(const fs::path& file) {
  std::ofstream out(file, std::ios::binary);
  out << "{\"name\": \"many keys\"";
  for (int i = 0; i < 100000; ++i) out << ",\n \"key" << i << "\": " << i;
  out << "\n}\n";
}

void generate(const std::string& name, const fs::path& file) {
  if (name == "csv_million_rows") return generate_csv_million_rows(file);
  if (name == "csv_long_field") return generate_csv_long_field(file);
  if (name == "urdf_huge_chain") return generate_urdf_huge_chain(file);
  if (name == "json_deep_nesting") return generate_json_deep_nesting(file);
  if (name == "json_many_keys") return generate_json_many_keys(file);
  FAIL() << "unknown generator '" << name << "'";
}

// ---- running the program ----------------------------------------------------------------

struct RunResult {
  bool timed_out = false;
  int status = 0;  // waitpid status
  std::string out, err;
};

// Sanitizer reports must end the process by a signal so that they are never mistaken
// for a clean error exit.
std::vector<std::string> child_environment() {
  std::vector<std::string> env;
  std::string asan = "ASAN_OPTIONS=", ubsan = "UBSAN_OPTIONS=";
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string v = *e;
    if (v.rfind("ASAN_OPTIONS=", 0) == 0) {
      asan = v + ":";
    } else if (v.rfind("UBSAN_OPTIONS=", 0) == 0) {
      ubsan = v + ":";
    } else {
      env.push_back(v);
    }
  }
  env.push_back(asan + "abort_on_error=1");
  env.push_back(ubsan + "halt_on_error=1:abort_on_error=1:print_stacktrace=1");
  return env;
}

RunResult run(const std::vector<std::string>& args, const fs::path& cwd, const fs::path& logs,
              double timeout) {
  RunResult r;
  const fs::path out_file = logs / "stdout.txt", err_file = logs / "stderr.txt";
  std::vector<std::string> argv_s = {PPFC_CLI};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_s = child_environment();
  std::vector<char*> envp;
  for (auto& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);

  const pid_t pid = fork();
  if (pid == 0) {
    const int o = open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0 || e < 0 || chdir(cwd.c_str()) != 0) _exit(126);
    dup2(o, 1);
    dup2(e, 2);
    execve(argv[0], argv.data(), envp.data());
    _exit(127);
  }
  if (pid < 0) {
    r.timed_out = true;
    return r;
  }
  const auto start = std::chrono::steady_clock::now();
  while (true) {
    const pid_t w = waitpid(pid, &r.status, WNOHANG);
    if (w == pid) break;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > timeout) {
      kill(pid, SIGKILL);
      waitpid(pid, &r.status, 0);
      r.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.out = read_file(out_file);
  r.err = read_file(err_file);
  return r;
}

std::string substitute(std::string s, const std::vector<std::pair<std::string, std::string>>& v) {
  for (const auto& [from, to] : v) {
    for (std::size_t pos; (pos = s.find(from)) != std::string::npos;)
      s.replace(pos, from.size(), to);
  }
  return s;
}

// Everything left in `dir` (recursively), as relative names.
std::vector<std::string> leftovers(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    names.push_back(fs::relative(e.path(), dir).string() + (e.is_directory() ? "/" : ""));
  }
  return names;
}

class Corpus : public ::testing::TestWithParam<Case> {};

TEST_P(Corpus, IsRefusedCleanly) {
  const Case& c = GetParam();
  const fs::path dir = kWork / c.name;
  fs::remove_all(dir);
  const fs::path in = dir / "in", cwd = dir / "run";
  fs::create_directories(in);
  fs::create_directories(cwd);

  fs::path file;
  if (!c.generate.empty()) {
    file = in / c.file;
    generate(c.generate, file);
    if (HasFatalFailure()) return;
  } else if (!c.file.empty()) {
    file = kCorpus / c.file;
    ASSERT_TRUE(fs::is_regular_file(file)) << file;
  }
  fs::path wrap;
  if (!c.wrap.empty()) {
    json w = {{"path", {{"source", "csv"}, {"csv_file", file.string()}}}};
    if (c.wrap == "ocp") {
      w["state"] = {{"q", {0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785}}};
    } else {
      ASSERT_EQ(c.wrap, "scenario");
    }
    wrap = in / (c.wrap + "_with_" + fs::path(c.file).stem().string() + ".json");
    std::ofstream(wrap) << w.dump(2) << "\n";
  }
  const std::vector<std::pair<std::string, std::string>> vars = {
      {"{file}", file.string()},
      {"{wrap}", wrap.string()},
      {"{out}", (cwd / "out").string()},
      {"{corpus}", kCorpus.string()},
      {"{source}", (kCorpus / ".." / "..").lexically_normal().string()}};
  std::vector<std::string> args;
  for (const auto& a : c.args) args.push_back(substitute(a, vars));

  std::string command = "ppfc";
  for (const auto& a : args) command += " " + a;
  SCOPED_TRACE(command);
  const RunResult r = run(args, cwd, dir, c.timeout);
  const std::string shown =
      "stderr:\n" + r.err.substr(0, 4000) + "\nstdout:\n" + r.out.substr(0, 2000);

  ASSERT_FALSE(r.timed_out) << "no answer within " << c.timeout << " s (a hang?)\n" << shown;
  ASSERT_FALSE(WIFSIGNALED(r.status))
      << "killed by signal " << WTERMSIG(r.status) << " (" << strsignal(WTERMSIG(r.status))
      << "): a crash, an abort or a sanitizer report\n"
      << shown;
  ASSERT_TRUE(WIFEXITED(r.status)) << shown;
  const int code = WEXITSTATUS(r.status);
  EXPECT_NE(code, 0) << "the bad input was accepted\n" << shown;
  EXPECT_NE(code, 127) << "the program could not be started\n" << shown;
  if (c.exit) {
    EXPECT_EQ(code, *c.exit) << shown;
  }
  for (const char* report : {"AddressSanitizer", "LeakSanitizer",
                             "runtime error:", "terminate called", "Segmentation fault"}) {
    EXPECT_EQ(r.err.find(report), std::string::npos) << "'" << report << "' in\n" << shown;
  }
  for (const auto& e : c.expect) {
    EXPECT_NE(r.err.find(e), std::string::npos) << "missing '" << e << "' in\n" << shown;
  }
  if (c.max_message > 0) {
    EXPECT_LE(r.err.size(), c.max_message) << "message too long\n" << shown.substr(0, 1000);
  }
  const auto left = leftovers(cwd);
  std::string list;
  for (const auto& l : left) list += " " + l;
  EXPECT_TRUE(left.empty()) << "left behind in " << cwd << ":" << list;
  if (!HasFailure()) fs::remove_all(dir);
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  return info.param.name;
}

INSTANTIATE_TEST_SUITE_P(Cases, Corpus, ::testing::ValuesIn(all_cases()), case_name);

// The manifest itself: readable, names unique, every committed corpus file used by a
// case (they are the fuzzers' seeds too; fuzz/ holds fuzzer findings that are not bad
// inputs), and at least 50 committed files.
TEST(CorpusManifest, CoversEveryCommittedFile) {
  ASSERT_TRUE(manifest_error.empty()) << manifest_error;
  std::set<std::string> names, used;
  for (const Case& c : all_cases()) {
    EXPECT_TRUE(names.insert(c.name).second) << "duplicate case name " << c.name;
    EXPECT_FALSE(c.expect.empty()) << c.name << ": no expected substring";
    if (c.generate.empty() && !c.file.empty()) used.insert(c.file);
    used.insert(c.uses.begin(), c.uses.end());
  }
  std::size_t committed = 0;
  for (const auto& e : fs::recursive_directory_iterator(kCorpus)) {
    if (!e.is_regular_file() || e.path().parent_path() == kCorpus) continue;
    // fuzz/: inputs of past fuzzer findings, run by the fuzz_regression_* tests.
    if (fs::relative(e.path(), kCorpus).begin()->string() == "fuzz") continue;
    ++committed;
    const std::string rel = fs::relative(e.path(), kCorpus).string();
    EXPECT_TRUE(used.count(rel)) << rel << " is not used by any case of manifest.json";
  }
  EXPECT_GE(committed, 50u);
  EXPECT_GE(all_cases().size(), 50u);
}

}  // namespace
