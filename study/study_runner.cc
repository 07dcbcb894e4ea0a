#include "study/study_runner.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "core/input_error.h"
#include "recognition/feature_models.h"
#include "study/trial_runner.h"
#include "study/trials_file.h"

namespace cogrec::study {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr const char* kTrialsFile = "trials.jsonl";
constexpr const char* kStudyFile = "study.json";
constexpr const char* kDone = "#done";

// write(2) until all of `text` is out; false on an error.
bool WriteAll(int fd, const std::string& text) {
  std::size_t at = 0;
  while (at < text.size()) {
    const ssize_t n = ::write(fd, text.data() + at, text.size() - at);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    at += static_cast<std::size_t>(n);
  }
  return true;
}

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

nlohmann::json ReadJsonFile(const fs::path& path) {
  if (!fs::is_regular_file(path)) {
    throw InputError(path.string() + ": no such file; is " + path.parent_path().string() +
                     " a study directory (written by `cogrec study`)?");
  }
  try {
    return nlohmann::json::parse(ReadText(path));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string() + ": not valid JSON (" + e.what() + ")");
  }
}

void WriteJsonFile(const fs::path& path, const nlohmann::json& json) {
  const fs::path staging = path.string() + ".partial";
  {
    std::ofstream out(staging);
    out << json.dump(2) << "\n";
    out.close();
    if (!out) throw InputError(path.string() + ": cannot write it");
  }
  fs::rename(staging, path);
}

// The first key whose values differ, for a message.
std::string FirstDifference(const nlohmann::json& a, const nlohmann::json& b) {
  for (const auto& [key, value] : a.items()) {
    if (!b.contains(key) || b[key] != value) {
      return "'" + key + "' is " + (b.contains(key) ? b[key].dump() : "absent") + ", not " +
             value.dump();
    }
  }
  for (const auto& [key, value] : b.items()) {
    if (!a.contains(key)) return "'" + key + "' is extra";
  }
  return "";
}

fs::path PrepareDirectory(const StudyConfig& study, const StudyRunOptions& options) {
  const fs::path dir(options.out_dir);
  const nlohmann::json wanted = StudyJson(study, options.shard_index, options.shard_count);
  std::error_code error;
  if (fs::exists(dir, error) && !fs::is_directory(dir)) {
    throw InputError(options.out_dir + ": exists and is not a directory; choose another --out");
  }
  const bool has_study = fs::exists(dir / kStudyFile);
  if (has_study) {
    if (!options.resume) {
      throw InputError(options.out_dir + ": already holds a study (" + kStudyFile +
                       "); pass --resume to continue it, or choose another --out");
    }
    const nlohmann::json found = ReadJsonFile(dir / kStudyFile);
    if (found != wanted) {
      throw InputError((dir / kStudyFile).string() + ": holds another study or shard (" +
                       FirstDifference(wanted, found) +
                       "); resume with the same study file and --shard, or choose another --out");
    }
    return dir;
  }
  if (fs::exists(dir) && !fs::is_empty(dir)) {
    throw InputError(options.out_dir + ": exists and is not a study directory; choose another "
                     "--out");
  }
  fs::create_directories(dir / "worlds", error);
  if (error) {
    throw InputError(options.out_dir + ": cannot create the study directory (" +
                     error.message() + "); choose another --out");
  }
  WriteJsonFile(dir / kStudyFile, wanted);
  return dir;
}

struct Task {
  int world = 0;
  std::vector<int> planners;
};

std::string TaskLine(const Task& task) {
  std::string line = std::to_string(task.world);
  // Appended piece by piece: `" " + std::to_string(p)` trips GCC 12's false -Wrestrict.
  for (int p : task.planners) line.append(" ").append(std::to_string(p));
  return line + "\n";
}

// A worker process: reads "world planner..." lines, runs them, writes each trial's JSON line and
// then "#done". Never returns.
[[noreturn]] void WorkerMain(const StudyConfig& study, const StudyRunOptions& options,
                             const recognition::ObjectModelSet* models, int task_fd,
                             int result_fd) {
  // Ends with the study process, whatever ends it.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  int status = 0;
  try {
    TrialRunner runner(study, options.out_dir, models, options.context);
    FILE* in = ::fdopen(task_fd, "r");
    char* buffer = nullptr;
    std::size_t capacity = 0;
    while (::getline(&buffer, &capacity, in) > 0) {
      std::istringstream line(buffer);
      Task task;
      line >> task.world;
      for (int p; line >> p;) task.planners.push_back(p);
      runner.RunWorld(task.world, task.planners, [&](const nlohmann::json& trial) {
        if (!WriteAll(result_fd, trial.dump() + "\n")) ::_exit(3);
      });
      if (!WriteAll(result_fd, std::string(kDone) + "\n")) ::_exit(3);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cogrec study: worker: %s\n", e.what());
    status = 2;
  }
  ::_exit(status);
}

struct Worker {
  pid_t pid = -1;
  int task_fd = -1, result_fd = -1;
  std::string pending;  // bytes read after the last newline
  std::optional<Task> task;
  std::set<int> reported;  // planners of the task whose line came
};

Worker Spawn(const StudyConfig& study, const StudyRunOptions& options,
             const recognition::ObjectModelSet* models, const std::vector<Worker>& others) {
  int tasks[2], results[2];
  if (::pipe2(tasks, O_CLOEXEC) != 0 || ::pipe2(results, O_CLOEXEC) != 0) {
    throw InputError(std::string("cogrec study: cannot create a pipe: ") + std::strerror(errno));
  }
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw InputError(std::string("cogrec study: cannot fork: ") + std::strerror(errno));
  if (pid == 0) {
    ::close(tasks[1]);
    ::close(results[0]);
    for (const Worker& w : others) {
      ::close(w.task_fd);
      ::close(w.result_fd);
    }
    WorkerMain(study, options, models, tasks[0], results[1]);
  }
  ::close(tasks[0]);
  ::close(results[1]);
  Worker worker;
  worker.pid = pid;
  worker.task_fd = tasks[1];
  worker.result_fd = results[0];
  return worker;
}

std::string DescribeExit(int status) {
  if (WIFSIGNALED(status)) return std::string("killed by signal ") + strsignal(WTERMSIG(status));
  return "exited with status " + std::to_string(WEXITSTATUS(status));
}

std::string Duration(double seconds) {
  char text[32];
  const int s = static_cast<int>(seconds + 0.5);
  if (s >= 3600) {
    std::snprintf(text, sizeof(text), "%dh%02dm", s / 3600, s / 60 % 60);
  } else {
    std::snprintf(text, sizeof(text), "%dm%02ds", s / 60, s % 60);
  }
  return text;
}

// Trials done of total, rate and time left on stderr: a bar redrawn in place on a terminal, a
// line every 5 % otherwise.
class Progress {
 public:
  Progress(bool enabled, int total, int done)
      : enabled_(enabled), tty_(::isatty(2) != 0), total_(total), done_(done), start_done_(done) {}
  void Add() {
    ++done_;
    if (!enabled_) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    const double rate = (done_ - start_done_) / std::max(elapsed, 1e-9);
    const double left = rate > 0 ? (total_ - done_) / rate : 0.0;
    const int percent = total_ > 0 ? 100 * done_ / total_ : 100;
    if (tty_) {
      constexpr int kWidth = 30;
      const int filled = total_ > 0 ? kWidth * done_ / total_ : kWidth;
      std::fprintf(stderr, "\r[%s%s] %d/%d trials, %.1f/min, %s left ",
                   std::string(filled, '#').c_str(), std::string(kWidth - filled, ' ').c_str(),
                   done_, total_, 60.0 * rate, Duration(left).c_str());
      if (done_ == total_) std::fprintf(stderr, "\n");
    } else if (percent / 5 > last_step_ || done_ == total_) {
      last_step_ = percent / 5;
      std::fprintf(stderr, "study: %d/%d trials (%d %%), %.1f trials/min, about %s left\n",
                   done_, total_, percent, 60.0 * rate, Duration(left).c_str());
    }
  }

 private:
  bool enabled_, tty_;
  int total_, done_, start_done_;
  int last_step_ = 0;
  Clock::time_point start_ = Clock::now();
};

}  // namespace

std::vector<nlohmann::json> ReadTrialLines(const std::string& dir, bool repair) {
  const fs::path path = fs::path(dir) / kTrialsFile;
  std::vector<nlohmann::json> trials;
  if (!fs::exists(path)) return trials;
  TrialLines file = ParseTrialLines(ReadText(path), path.string());
  if (repair && file.partial_last_line) fs::resize_file(path, file.complete_size);
  for (TrialLine& line : file.lines) trials.push_back(std::move(line.trial));
  return trials;
}

StudyRunSummary RunStudy(const StudyConfig& study, const StudyRunOptions& options) {
  const auto start = Clock::now();
  if (options.jobs < 1 || options.jobs > 256) throw InputError("--jobs: must be in [1, 256]");
  if (options.shard_count < 1 || options.shard_index < 1 ||
      options.shard_index > options.shard_count) {
    throw InputError("--shard: must be I/N with 1 <= I <= N, got " +
                     std::to_string(options.shard_index) + "/" +
                     std::to_string(options.shard_count));
  }
  // Read before anything is written: a bad models file leaves no directory behind. A
  // planning-only study recognises nothing and reads none.
  recognition::ObjectModelSet models;
  if (study.mode == StudyMode::kFull) {
    if (!fs::is_regular_file(options.models_path)) {
      throw InputError("object models " + options.models_path +
                       ": no such file; build them (`ninja -C build object_models`) or pass "
                       "--models FILE");
    }
    models = recognition::ReadObjectModels(options.models_path);
  }
  const fs::path dir = PrepareDirectory(study, options);

  std::set<int> done;
  for (const nlohmann::json& trial : ReadTrialLines(dir.string(), /*repair=*/true)) {
    done.insert(trial["trial"].get<int>());
  }
  StudyRunSummary summary;
  std::deque<Task> todo;
  const int planners = static_cast<int>(study.planners.size());
  for (int world = options.shard_index - 1; world < study.worlds(); world += options.shard_count) {
    Task task{world, {}};
    for (int p = 0; p < planners; ++p) {
      ++summary.trials;
      if (done.count(TrialIndex(study, world, p))) {
        ++summary.already_done;
      } else {
        task.planners.push_back(p);
      }
    }
    if (!task.planners.empty()) todo.push_back(task);
  }

  const int trials_fd =
      ::open((dir / kTrialsFile).c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (trials_fd < 0) {
    throw InputError((dir / kTrialsFile).string() + ": cannot open it: " + std::strerror(errno));
  }
  Progress progress(options.progress, summary.trials, summary.already_done);
  auto record = [&](const nlohmann::json& trial) {
    if (!WriteAll(trials_fd, trial.dump() + "\n")) {
      throw InputError((dir / kTrialsFile).string() + ": cannot append a trial: " +
                       std::strerror(errno));
    }
    ++summary.ran;
    if (!trial["error"].is_null()) ++summary.errors;
    progress.Add();
  };
  // Workers that die while a signal-less pipe write is pending must not end the study.
  ::signal(SIGPIPE, SIG_IGN);

  std::vector<Worker> workers;
  auto give_work = [&](Worker& w) {
    if (todo.empty()) {
      ::close(w.task_fd);
      w.task_fd = -1;
      w.task.reset();
      return;
    }
    w.task = todo.front();
    todo.pop_front();
    w.reported.clear();
    if (!WriteAll(w.task_fd, TaskLine(*w.task))) {
      // The worker is gone; its end of file on the result pipe reports it.
    }
  };
  const int jobs = std::min<int>(options.jobs, static_cast<int>(todo.size()));
  for (int k = 0; k < jobs; ++k) {
    workers.push_back(Spawn(study, options, &models, workers));
    give_work(workers.back());
  }

  while (!workers.empty()) {
    std::vector<pollfd> fds;
    for (const Worker& w : workers) fds.push_back({w.result_fd, POLLIN, 0});
    if (::poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;
      throw InputError(std::string("cogrec study: poll: ") + std::strerror(errno));
    }
    for (std::size_t k = 0; k < workers.size(); ++k) {
      if (fds[k].revents == 0) continue;
      Worker& w = workers[k];
      char buffer[65536];
      const ssize_t n = ::read(w.result_fd, buffer, sizeof(buffer));
      if (n < 0 && errno == EINTR) continue;
      if (n > 0) {
        w.pending.append(buffer, static_cast<std::size_t>(n));
        for (std::size_t end; (end = w.pending.find('\n')) != std::string::npos;) {
          const std::string line = w.pending.substr(0, end);
          w.pending.erase(0, end + 1);
          if (line == kDone) {
            give_work(w);
            continue;
          }
          const nlohmann::json trial = nlohmann::json::parse(line);
          w.reported.insert(trial["trial"].get<int>());
          record(trial);
        }
        continue;
      }
      // End of file: the worker has exited.
      int status = 0;
      ::waitpid(w.pid, &status, 0);
      ::close(w.result_fd);
      if (w.task_fd >= 0) ::close(w.task_fd);
      if (w.task) {
        // What it was running is a trial that could not run, not a hole in the study.
        const WorldKey key = KeyOf(study, w.task->world);
        for (int p : w.task->planners) {
          if (w.reported.count(TrialIndex(study, key.world, p))) continue;
          nlohmann::json trial = TrialHead(study, key, p);
          trial["error"] = "the worker process running this trial " + DescribeExit(status);
          record(trial);
        }
      }
      workers.erase(workers.begin() + k);
      if (!todo.empty()) {
        workers.push_back(Spawn(study, options, &models, workers));
        give_work(workers.back());
      }
      break;  // `fds` no longer matches `workers`
    }
  }
  ::close(trials_fd);
  summary.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  return summary;
}

MergeSummary MergeStudies(const std::vector<std::string>& dirs, const std::string& out_dir) {
  if (dirs.empty()) throw InputError("cogrec study merge: give the study directories to merge");
  nlohmann::json study;
  std::map<long long, nlohmann::json> trials;
  std::map<long long, std::string> trial_dir;
  for (const std::string& dir : dirs) {
    nlohmann::json this_study = ReadJsonFile(fs::path(dir) / kStudyFile);
    if (!this_study.is_object()) {
      throw InputError((fs::path(dir) / kStudyFile).string() + ": not a study description");
    }
    this_study.erase("shard");
    if (study.is_null()) {
      study = this_study;
    } else if (this_study != study) {
      throw InputError(dir + ": is a run of another study than " + dirs.front() + " (" +
                       FirstDifference(study, this_study) + ")");
    }
    for (nlohmann::json& trial : ReadTrialLines(dir)) {
      const long long index = trial["trial"].get<long long>();
      if (trial_dir.count(index)) {
        throw InputError(dir + ": trial " + std::to_string(index) + " is also in " +
                         trial_dir[index] + "; merge disjoint runs (the shards of one study)");
      }
      trial_dir[index] = dir;
      trials[index] = std::move(trial);
    }
  }
  const fs::path out(out_dir);
  std::error_code error;
  if (fs::exists(out) && !(fs::is_directory(out) && fs::is_empty(out))) {
    throw InputError(out_dir + ": exists; merge into a new --out");
  }
  fs::create_directories(out / "worlds", error);
  if (error) {
    throw InputError(out_dir + ": cannot create it (" + error.message() + "); choose another --out");
  }
  for (const std::string& dir : dirs) {
    const fs::path worlds = fs::path(dir) / "worlds";
    if (!fs::is_directory(worlds)) continue;
    fs::copy(worlds, out / "worlds",
             fs::copy_options::recursive | fs::copy_options::overwrite_existing, error);
    if (error) {
      throw InputError(worlds.string() + ": cannot copy it to " + out_dir + " (" +
                       error.message() + ")");
    }
  }
  study["shard"] = "1/1";
  WriteJsonFile(out / kStudyFile, study);
  std::string text;
  for (const auto& [index, trial] : trials) text += trial.dump() + "\n";
  std::ofstream file(out / kTrialsFile);
  file << text;
  file.close();
  if (!file) throw InputError((out / kTrialsFile).string() + ": cannot write it");
  MergeSummary summary;
  summary.trials = static_cast<int>(trials.size());
  summary.expected = study.value("trials", 0);
  return summary;
}

}  // namespace cogrec::study
