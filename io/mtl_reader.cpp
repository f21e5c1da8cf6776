// MTL material libraries: see mtl_reader.h for the contract.
#include <io/mtl_reader.h>

#include <io/decimal_number.h>
#include <io/mesh_reader.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>

namespace ffraster {

namespace {

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

std::string_view trimmed(std::string_view text) {
  while (!text.empty() && isSpace(text.front())) text.remove_prefix(1);
  while (!text.empty() && isSpace(text.back())) text.remove_suffix(1);
  return text;
}

// The first word of `text` (moved past it and the spaces after it).
std::string_view nextWord(std::string_view& text) {
  text = trimmed(text);
  std::size_t end = 0;
  while (end < text.size() && !isSpace(text[end])) ++end;
  const std::string_view word = text.substr(0, end);
  text = trimmed(text.substr(end));
  return word;
}

bool isNumber(std::string_view word) {
  float value;
  return !word.empty() && parseFloat(word.data(), word.data() + word.size(), value) == word.data() + word.size();
}

// map_Kd's options and how many words follow each (-o, -s and -t take one to three numbers).
int optionWords(std::string_view option) {
  if (option == "-o" || option == "-s" || option == "-t") return 3;
  if (option == "-mm") return 2;
  return 1;  // -blendu -blendv -bm -boost -cc -clamp -imfchan -texres -type
}

class MtlParser {
 public:
  MtlParser(const std::string& model_path, const std::string& mtl_path, MtlLibrary& library)
      : model_path_(model_path), mtl_path_(mtl_path), library_(library) {}

  void line(std::string_view text, int line_number) {
    line_number_ = line_number;
    const std::size_t hash = text.find('#');
    if (hash != std::string_view::npos) text = text.substr(0, hash);
    const std::string_view keyword = nextWord(text);
    if (keyword.empty()) return;
    if (keyword == "newmtl") {
      finish();
      const std::string name(text);
      const auto [at, inserted] = library_.index.emplace(name, library_.materials.size());
      if (inserted) library_.materials.emplace_back();
      current_ = at->second;
      material() = FileMaterial{name, Material{}, std::nullopt};
      has_d_ = false;
      tr_.reset();
      return;
    }
    if (current_ == kNone) return;  // statements before the first newmtl belong to no material
    Material& m = material().material;
    if (keyword == "Ka") color(text, m.ambient);
    else if (keyword == "Kd") color(text, m.diffuse);
    else if (keyword == "Ks") color(text, m.specular);
    else if (keyword == "Ke") color(text, m.emission);
    else if (keyword == "Ns") m.shininess = std::clamp(number(text), 0.0f, 128.0f);
    else if (keyword == "d") {
      m.diffuse.a = number(text);
      has_d_ = true;
    } else if (keyword == "Tr") {
      tr_ = number(text);
    } else if (keyword == "map_Kd") {
      baseColorMap(text);
    } else if (keyword.rfind("map_", 0) == 0 || keyword == "bump" || keyword == "disp" || keyword == "decal" ||
               keyword == "refl" || keyword == "norm") {
      note("MTL " + std::string(keyword) + " maps");
    }
  }

  // The material being read is complete: Tr applies when it had no d.
  void finish() {
    if (current_ != kNone && !has_d_ && tr_) material().material.diffuse.a = 1.0f - *tr_;
  }

 private:
  static constexpr std::size_t kNone = ~std::size_t(0);
  FileMaterial& material() { return library_.materials[current_]; }

  [[noreturn]] void refuse(const std::string& what) const {
    refuseMeshFile(model_path_, "material library " + mtl_path_ + ", line " + std::to_string(line_number_) + ": " + what);
  }

  void note(const std::string& what) {
    if (std::find(library_.not_drawn.begin(), library_.not_drawn.end(), what) == library_.not_drawn.end()) {
      library_.not_drawn.push_back(what);
    }
  }

  float number(std::string_view& text) {
    const std::string_view word = nextWord(text);
    float value = 0;
    if (!isNumber(word)) refuse("'" + std::string(word.substr(0, 40)) + "' is not a number");
    parseFloat(word.data(), word.data() + word.size(), value);
    if (!std::isfinite(value)) refuse("'" + std::string(word.substr(0, 40)) + "' is not a finite number");
    return value;
  }

  void color(std::string_view text, glm::vec4& out) {
    if (text.rfind("spectral", 0) == 0 || text.rfind("xyz", 0) == 0) {
      note("MTL colours given as spectral or xyz");
      return;
    }
    const float r = number(text);
    if (text.empty()) {
      out = glm::vec4(r, r, r, out.a);
      return;
    }
    const float g = number(text), b = number(text);
    out = glm::vec4(r, g, b, out.a);
  }

  void baseColorMap(std::string_view text) {
    bool options = false;
    while (!text.empty() && text.front() == '-') {
      const std::string_view option = nextWord(text);
      options = true;
      for (int k = optionWords(option); k > 0 && !text.empty(); --k) {
        std::string_view rest = text;
        const std::string_view word = nextWord(rest);
        if (k < optionWords(option) && !isNumber(word)) break;  // -o, -s and -t take 1 to 3 numbers
        text = rest;
      }
    }
    if (options) note("map_Kd options (-s, -o, -clamp, ...)");
    if (text.empty()) return;
    std::string name(text);
    std::replace(name.begin(), name.end(), '\\', '/');
    FileTexture texture;
    texture.path = (std::filesystem::path(mtl_path_).parent_path() / std::filesystem::path(name).lexically_normal()).string();
    texture.label = texture.path;
    material().base_color_texture = texture;
  }

  const std::string& model_path_;
  const std::string& mtl_path_;
  MtlLibrary& library_;
  int line_number_ = 0;
  std::size_t current_ = kNone;  // into library_.materials
  bool has_d_ = false;
  std::optional<float> tr_;
};

}  // namespace

void readMtlLibrary(const std::string& model_path, const std::string& mtl_path, std::string_view bytes, MtlLibrary& library) {
  MtlParser parser(model_path, mtl_path, library);
  int number = 1;
  for (std::size_t pos = 0; pos <= bytes.size(); ++number) {
    const std::size_t end = std::min(bytes.find('\n', pos), bytes.size());
    parser.line(bytes.substr(pos, end - pos), number);
    pos = end + 1;
  }
  parser.finish();
}

}  // namespace ffraster
