// Option text: how the tool's options read in --help and in their error messages.
//
// Contract: CLI11's default help shows its type tags (`ENUM:value in {eye->0,world->1} OR
// {0,1}`, `INT:INT in [0 - 1024]`) and accepts an enum's number for its name. These helpers
// give an option a type name a user reads (`eye|world`, `N (0 to 1024)`) and a validator
// whose message names the option and what it takes, e.g.
// `--normal-space: 'World' is not one of eye, world`. A choice is taken by name only.
#ifndef FFRASTER_APPS_OPTION_TEXT_H
#define FFRASTER_APPS_OPTION_TEXT_H

#include <CLI/CLI.hpp>

#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace ffraster {

// "a|b|c" and "a, b, c".
std::string joinNames(const std::vector<std::string>& names, const char* separator);

// Accepts exactly one of `names`; with `values`, replaces the name by the value at its index.
CLI::Validator choiceValidator(std::vector<std::string> names, std::vector<std::string> values = {});

// An enum option taken by name: `choices` is any sequence of (name, enumerator) pairs, whose
// order is the help's order.
template <typename Enum, typename Choices>
CLI::Option* addChoiceOption(CLI::App& command, const std::string& flags, Enum& target, const Choices& choices,
                             const std::string& description) {
  std::vector<std::string> names, values;
  for (const auto& [name, value] : choices) {
    names.push_back(name);
    values.push_back(std::to_string(static_cast<std::underlying_type_t<Enum>>(value)));
  }
  return command.add_option(flags, target, description)
      ->type_name(joinNames(names, "|"))
      ->transform(choiceValidator(names, values));
}

// A whole number in [low, high]: the help reads `N (low to high)`, a bad value
// `--threads: '2000' is not a whole number from 0 to 1024`.
CLI::Option* inIntegerRange(CLI::Option* option, long long low, long long high);

}  // namespace ffraster

#endif  // FFRASTER_APPS_OPTION_TEXT_H
