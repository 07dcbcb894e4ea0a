#include "app/command_options.h"

#include <cstdio>

namespace cogrec::app {
namespace {

std::string Number(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", value);
  return text;
}

}  // namespace

CommandOptions::Option& CommandOptions::Option::Required() {
  cli_->required();
  return *this;
}

CommandOptions::Option& CommandOptions::Option::ShowDefault() {
  cli_->capture_default_str();
  return *this;
}

CommandOptions::Option& CommandOptions::Option::AtLeast(double min) {
  min_ = min;
  AppendHelp("at least " + Number(min));
  return *this;
}

CommandOptions::Option& CommandOptions::Option::InRange(double min, double max) {
  min_ = min;
  max_ = max;
  AppendHelp("in [" + Number(min) + ", " + Number(max) + "]");
  return *this;
}

CommandOptions::Option& CommandOptions::Option::OneOf(const std::vector<std::string>& choices) {
  // --help shows the choices as CLI11 lists them: TEXT:{a,b,c}.
  cli_->check(CLI::IsMember(choices));
  return *this;
}

CommandOptions::Option& CommandOptions::Option::Sets(std::string field) {
  fields_.push_back(std::move(field));
  return *this;
}

CommandOptions::Option& CommandOptions::Option::Excludes(const Option& other) {
  cli_->excludes(other.cli_);
  return *this;
}

// The flag as typed ("--azimuths"), or a positional argument's name.
std::string CommandOptions::Option::Name() const {
  const std::vector<std::string>& long_names = cli_->get_lnames();
  if (!long_names.empty()) return "--" + long_names.front();
  return cli_->get_name();
}

void CommandOptions::Option::AppendHelp(const std::string& text) {
  cli_->description(cli_->get_description() + " (" + text + ")");
}

void CommandOptions::Option::Check() const {
  if (parse_) parse_();
  if (!numbers_ || (!min_ && !max_)) return;
  for (double value : numbers_()) {
    if (max_ ? !(value >= *min_ && value <= *max_) : !(value >= *min_)) {
      const std::string rule = max_ ? "in [" + Number(*min_) + ", " + Number(*max_) + "]"
                                    : "at least " + Number(*min_);
      throw InputError(Name() + ": must be " + rule + ", got " + Number(value));
    }
  }
}

CommandOptions::Option& CommandOptions::Repeated(const std::string& name,
                                                 std::vector<std::string>* target,
                                                 const std::string& help) {
  return Add(command_->add_option(name, *target, help), nullptr);
}

CommandOptions::Option& CommandOptions::Switch(const std::string& name, bool* target,
                                               const std::string& help) {
  return Add(command_->add_flag(name, *target, help), nullptr);
}

CommandOptions::Option& CommandOptions::GlContext(sim::GlContextKind* target) {
  return Parsed<sim::GlContextKind>("--context", target, sim::ToString(*target),
                                    sim::ParseGlContextKind,
                                    "Offscreen GL context: osmesa or egl");
}

void CommandOptions::Check() const {
  for (const Option& option : options_) option.Check();
}

std::string CommandOptions::InFlagTerms(const std::string& error) const {
  for (const Option& option : options_) {
    for (const std::string& field : option.fields_) {
      const std::size_t n = field.size();
      // The whole field name, not the start of a longer one.
      if (error.compare(0, n, field) == 0 && (error.size() == n || error[n] == ':' ||
                                               error[n] == ' ' || error[n] == '[')) {
        return option.Name() + error.substr(n);
      }
    }
  }
  return error;
}

CommandOptions::Option& CommandOptions::Add(CLI::Option* cli,
                                            std::function<std::vector<double>()> numbers) {
  return options_.emplace_back(cli, std::move(numbers));
}

Action CheckedAction(std::shared_ptr<const CommandOptions> options, std::function<int()> run) {
  return [options = std::move(options), run = std::move(run)] {
    options->Check();
    return run();
  };
}

}  // namespace cogrec::app
