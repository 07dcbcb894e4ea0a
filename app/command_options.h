#pragma once

#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/input_error.h"
#include "sim/gl/gl_context.h"

namespace cogrec::app {

// What a subcommand runs when chosen: returns the process exit status; bad input is thrown as
// InputError.
using Action = std::function<int()>;

// One subcommand's options, each declared once: its flag, value kind (the target's type), help
// text, range and target. The declarations register the flags with CLI11, which writes --help and
// rejects a value of the wrong kind; Check() then applies the ranges and parses, and CheckParams()
// a params struct's IsValid, every error naming the flag the user typed, never a params field.
class CommandOptions {
 public:
  explicit CommandOptions(CLI::App* command) : command_(command) {}
  CommandOptions(const CommandOptions&) = delete;
  CommandOptions& operator=(const CommandOptions&) = delete;

  // A declared option; its rules chain.
  class Option {
   public:
    Option& Required();
    // Shows the target's value before parsing as the default in --help.
    Option& ShowDefault();
    // Every value must be >= min.
    Option& AtLeast(double min);
    // Every value must be in [min, max].
    Option& InRange(double min, double max);
    // The value must be one of `choices` (checked while parsing, before any file is read).
    Option& OneOf(const std::vector<std::string>& choices);
    // The params field this flag sets, as that struct's IsValid message names it
    // ("TrainingParams.distances_m"): CheckParams reports its errors under the flag.
    Option& Sets(std::string field);
    // The two may not be given together.
    Option& Excludes(const Option& other);

    // Made by CommandOptions only.
    Option(CLI::Option* cli, std::function<std::vector<double>()> numbers)
        : cli_(cli), numbers_(std::move(numbers)) {}

   private:
    friend class CommandOptions;
    std::string Name() const;
    void AppendHelp(const std::string& text);
    void Check() const;

    CLI::Option* cli_;
    // The option's values as numbers (none for text or an optional not given).
    std::function<std::vector<double>()> numbers_;
    std::optional<double> min_, max_;
    // Turns the parsed text into the target; throws InputError naming the flag.
    std::function<void()> parse_;
    std::vector<std::string> fields_;
  };

  // One value: int, unsigned, double, std::string or a std::optional of one (unset when not
  // given).
  template <typename T>
  Option& Value(const std::string& name, T* target, const std::string& help) {
    return Add(command_->add_option(name, *target, help), NumbersOf(target));
  }
  // Comma-separated values.
  template <typename T>
  Option& List(const std::string& name, std::vector<T>* target, const std::string& help) {
    Option& option = Add(command_->add_option(name, *target, help), NumbersOf(target));
    option.cli_->delimiter(',');
    return option;
  }
  // One value each time the option is given (or each positional argument).
  Option& Repeated(const std::string& name, std::vector<std::string>* target,
                   const std::string& help);
  // A flag without a value.
  Option& Switch(const std::string& name, bool* target, const std::string& help);
  // Text that parse(text, flag) turns into *target after parsing, when the option is given or
  // `default_text` is not empty; parse throws InputError naming the flag.
  template <typename T>
  Option& Parsed(const std::string& name, T* target, std::string default_text,
                 std::function<T(const std::string& text, const std::string& flag)> parse,
                 const std::string& help) {
    std::string& text = texts_.emplace_back(std::move(default_text));
    Option& option = Add(command_->add_option(name, text, help), nullptr);
    if (!text.empty()) option.ShowDefault();
    const Option* self = &option;
    option.parse_ = [self, &text, target, parse] {
      if (self->cli_->count() > 0 || !text.empty()) *target = parse(text, self->Name());
    };
    return option;
  }
  // --context: the offscreen GL context, osmesa (the default) or egl.
  Option& GlContext(sim::GlContextKind* target);

  // Applies every option's range and parse, in declaration order; throws InputError
  // "FLAG: must be ..., got V" for the first that fails.
  void Check() const;

  // `params.IsValid` with its message in the terms of the flag that sets the field; throws
  // InputError.
  template <typename Params>
  void CheckParams(const Params& params) const {
    std::string error;
    if (!params.IsValid(&error)) throw InputError(InFlagTerms(error));
  }

  // An IsValid message with its field replaced by the flag declared to set it (Sets); unchanged
  // when no declared field starts it.
  std::string InFlagTerms(const std::string& error) const;

 private:
  Option& Add(CLI::Option* cli, std::function<std::vector<double>()> numbers);

  template <typename T>
  static std::function<std::vector<double>()> NumbersOf(const T* target) {
    if constexpr (std::is_arithmetic_v<T>) {
      return [target] { return std::vector<double>{static_cast<double>(*target)}; };
    } else if constexpr (std::is_same_v<T, std::optional<int>> ||
                         std::is_same_v<T, std::optional<unsigned>> ||
                         std::is_same_v<T, std::optional<double>>) {
      return [target] {
        return *target ? std::vector<double>{static_cast<double>(**target)} : std::vector<double>{};
      };
    } else if constexpr (std::is_same_v<T, std::vector<double>> ||
                         std::is_same_v<T, std::vector<int>>) {
      return [target] { return std::vector<double>(target->begin(), target->end()); };
    } else {
      return nullptr;
    }
  }

  CLI::App* command_;
  std::deque<Option> options_;     // stable addresses for the parse closures
  std::deque<std::string> texts_;  // the text of Parsed options
};

// An action that checks `options` before running `run`; `options` lives as long as the action.
Action CheckedAction(std::shared_ptr<const CommandOptions> options, std::function<int()> run);

}  // namespace cogrec::app
