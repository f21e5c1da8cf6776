// Option text: see option_text.h for the contract.
#include <apps/option_text.h>

#include <charconv>

namespace ffraster {

std::string joinNames(const std::vector<std::string>& names, const char* separator) {
  std::string joined;
  for (const std::string& name : names) joined += (joined.empty() ? "" : separator) + name;
  return joined;
}

CLI::Validator choiceValidator(std::vector<std::string> names, std::vector<std::string> values) {
  // An empty description keeps CLI11 from appending the list to the option's type name.
  return CLI::Validator(
      [names, values](std::string& input) -> std::string {
        for (std::size_t i = 0; i < names.size(); ++i) {
          if (input != names[i]) continue;
          if (!values.empty()) input = values[i];
          return {};
        }
        return "'" + input + "' is not one of " + joinNames(names, ", ");
      },
      "");
}

CLI::Option* inIntegerRange(CLI::Option* option, long long low, long long high) {
  const std::string range = std::to_string(low) + " to " + std::to_string(high);
  const CLI::Validator check(
      [low, high, range](std::string& input) -> std::string {
        long long value = 0;
        const char* end = input.data() + input.size();
        const auto [stop, error] = std::from_chars(input.data(), end, value);
        if (error == std::errc() && stop == end && value >= low && value <= high) return {};
        return "'" + input + "' is not a whole number from " + range;
      },
      "");
  return option->type_name("N (" + range + ")")->check(check);
}

}  // namespace ffraster
