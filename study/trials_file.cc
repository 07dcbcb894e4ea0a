#include "study/trials_file.h"

#include <map>

#include "core/input_error.h"

namespace cogrec::study {

TrialLines ParseTrialLines(const std::string& text, const std::string& where) {
  TrialLines file;
  const std::size_t last_newline = text.rfind('\n');
  file.complete_size = last_newline == std::string::npos ? 0 : last_newline + 1;
  file.partial_last_line = file.complete_size < text.size();
  std::map<long long, int> line_of_trial;
  std::size_t begin = 0;
  for (int line = 1; begin < file.complete_size; ++line) {
    const std::size_t end = text.find('\n', begin);
    const std::string at = where + ":" + std::to_string(line);
    nlohmann::json trial;
    try {
      trial = nlohmann::json::parse(text.substr(begin, end - begin));
    } catch (const nlohmann::json::parse_error& e) {
      throw InputError(at + ": not valid JSON (syntax error at byte " + std::to_string(e.byte) +
                       ")");
    }
    if (!trial.is_object() || !trial.contains("trial") || !trial["trial"].is_number_integer()) {
      throw InputError(at + ": not a trial (a JSON object with an integer \"trial\")");
    }
    const long long index = trial["trial"].get<long long>();
    const auto [first, fresh] = line_of_trial.emplace(index, line);
    if (!fresh) {
      throw InputError(at + ": trial " + std::to_string(index) + " appears again (first at line " +
                       std::to_string(first->second) + ")");
    }
    file.lines.push_back({line, std::move(trial)});
    begin = end + 1;
  }
  return file;
}

}  // namespace cogrec::study
