// `ffraster diff A B [-fail F] [-failpercent P] [-warn W] [-warnpercent P] [-o DIFF]`:
// compares two images the way OpenImageIO's idiff does and prints the golden tests'
// statistics (apps/image_compare.h).
//
// Contract: both images are read as 8-bit RGBA, PNG through libpng, other formats through
// the OpenImageIO module (io/image_file.h, loaded only for them; a missing alpha is
// opaque). Thresholds are in the images' [0, 1] range, one 8-bit step being 1/255; with
// the defaults (idiff's 1e-6) any difference fails. Options take one or two leading
// dashes (idiff spells them -fail; --fail works too). With -o the amplified difference
// image (16x per channel) is written, whatever the verdict, when the sizes agree.
// Exit status, as idiff 2.4's: 0 PASS, 1 WARNING, 2 FAILURE (also when the sizes differ:
// idiff's enum reserves 3 for that but idiff 2.4.7 reports it as FAILURE, status 2, and so
// do we), 4 an image cannot be read or the difference image cannot be written. A malformed
// command line also exits 2 (the tool's bad-input status) after printing an error.
#include "command_line.h"

#include <apps/image_compare.h>
#include <io/image_file.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace ffraster {

namespace {

inline constexpr int kExitFileError = 4;

struct DiffArguments {
  std::string a, b;
  std::string output_path;  // empty: no difference image
  CompareThresholds thresholds;
};

const char* const kDiffUsage =
    "compare two images like OpenImageIO's idiff: exit 0 PASS, 1 WARNING, 2 FAILURE, 3 size "
    "differs, 4 file error\n"
    "  ffraster diff A B [-fail F] [-failpercent P] [-warn W] [-warnpercent P] [-o DIFF.png]\n"
    "  F, W: per-channel threshold in [0,1] (8-bit step = 1/255), default 1e-6 (exact)\n"
    "  P: percentage of pixels allowed above the threshold, default 0";

// "-fail" and "--fail" are the same option; anything else keeps its spelling.
std::string optionName(const std::string& word) {
  if (word.size() > 2 && word[0] == '-' && word[1] == '-') return word.substr(1);
  return word;
}

std::optional<double> parseNumber(const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !(value >= 0.0)) return std::nullopt;
  return value;
}

double* thresholdSlot(CompareThresholds& t, const std::string& name) {
  if (name == "-fail") return &t.fail;
  if (name == "-failpercent") return &t.fail_percent;
  if (name == "-warn") return &t.warn;
  if (name == "-warnpercent") return &t.warn_percent;
  return nullptr;
}

// Parses the words after `diff`; returns an error message, empty on success.
std::string parseDiffWords(const std::vector<std::string>& words, DiffArguments& args) {
  std::vector<std::string> files;
  for (std::size_t i = 0; i < words.size(); ++i) {
    const std::string name = optionName(words[i]);
    const bool is_option = name.size() > 1 && name[0] == '-';
    if (!is_option) {
      files.push_back(words[i]);
      continue;
    }
    if (i + 1 >= words.size()) return "diff: " + words[i] + " needs a value";
    const std::string& value = words[++i];
    if (name == "-o") {
      args.output_path = value;
    } else if (double* slot = thresholdSlot(args.thresholds, name)) {
      const std::optional<double> number = parseNumber(value);
      if (!number) return "diff: " + words[i - 1] + " needs a non-negative number, got '" + value + "'";
      *slot = *number;
    } else {
      return "diff: unknown option " + words[i - 1];
    }
  }
  if (files.size() != 2) return "diff: needs exactly two images, got " + std::to_string(files.size());
  args.a = files[0];
  args.b = files[1];
  return {};
}

void printPercentLine(std::uint64_t count, std::uint64_t pixels, double threshold) {
  const double percent = pixels ? 100.0 * double(count) / double(pixels) : 0.0;
  std::printf("  %llu pixels (%.3g%%) over %g\n", static_cast<unsigned long long>(count), percent, threshold);
}

// idiff's report, in [0, 1] units, then the golden tests' one-line summary.
void printReport(const DiffArguments& args, const ImageDifference& d, CompareVerdict verdict) {
  std::printf("Comparing \"%s\" and \"%s\"\n", args.a.c_str(), args.b.c_str());
  if (d.same_size) {
    std::printf("  Mean error = %.6g\n", d.mean_difference / 255.0);
    if (d.max_difference > 0) {
      std::printf("  Max error  = %.6g (%d/255) @ (%d, %d, %c)\n", d.max_difference / 255.0,
                  d.max_difference, d.max_x, d.max_y, "RGBA"[d.max_channel]);
    } else {
      std::printf("  Max error  = 0\n");
    }
    printPercentLine(d.pixelsAbove(args.thresholds.warn), d.pixels, args.thresholds.warn);
    printPercentLine(d.pixelsAbove(args.thresholds.fail), d.pixels, args.thresholds.fail);
  }
  std::printf("  %s\n%s\n", d.summary().c_str(), verdictName(verdict));
}

int exitStatus(CompareVerdict verdict) {
  return verdict == CompareVerdict::kDifferentSize ? int(CompareVerdict::kFailure) : int(verdict);
}

// Both images decode at once, one on a second thread (a PNG is one zlib stream: its decode
// runs on one core). Should both fail, a's error is the one reported, as when read in turn.
void readBoth(const DiffArguments& args, Rgba8Image& a, Rgba8Image& b) {
  std::exception_ptr b_error;
  std::thread second([&] {
    try {
      b = readImage(args.b);
    } catch (...) {
      b_error = std::current_exception();
    }
  });
  std::exception_ptr a_error;
  try {
    a = readImage(args.a);
  } catch (...) {
    a_error = std::current_exception();
  }
  second.join();
  if (a_error) std::rethrow_exception(a_error);
  if (b_error) std::rethrow_exception(b_error);
}

int runDiff(const DiffArguments& args) {
  Rgba8Image a, b;
  try {
    readBoth(args, a, b);
  } catch (const ImageFileError& e) {
    return fail(kExitFileError, e.what());
  } catch (const IoError& e) {
    return fail(kExitFileError, e.what());
  }
  const ImageDifference difference = compareImages(a, b);
  const CompareVerdict verdict = judgeDifference(difference, args.thresholds);
  printReport(args, difference, verdict);
  if (!args.output_path.empty() && difference.same_size) {
    try {
      writeImage(args.output_path, differenceImage(a, b));
    } catch (const ImageFileError& e) {
      return fail(kExitFileError, e.what());
    } catch (const IoError& e) {
      return fail(kExitFileError, e.what());
    }
  }
  return exitStatus(verdict);
}

}  // namespace

void addDiffCommand(CLI::App& app, CommandResult& result) {
  CLI::App* command = app.add_subcommand("diff", kDiffUsage);
  // idiff's single-dash long options are not CLI11's style: take the words verbatim.
  command->allow_extras();
  command->prefix_command();
  command->callback([command, &result] {
    DiffArguments args;
    const std::string error = parseDiffWords(command->remaining(), args);
    result.exit_status = error.empty() ? runDiff(args) : fail(kExitBadInput, error);
  });
}

}  // namespace ffraster
