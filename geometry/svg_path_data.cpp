// SVG path data and point lists (SVG 1.1, section 8.3), straight segments only.
#include "geometry/svg_path_data.hpp"

#include <fmt/format.h>

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <string>

namespace diefill::geometry {

namespace {

// Reads path data left to right: numbers, command letters and separators.
class PathScanner {
 public:
  explicit PathScanner(std::string_view text) : text_(text) {}

  void skip_separators() {
    while (at_ < text_.size() && (std::isspace(static_cast<unsigned char>(text_[at_])) || text_[at_] == ',')) ++at_;
  }
  bool done() {
    skip_separators();
    return at_ >= text_.size();
  }
  // Whether a number starts here (after separators): a sign, a digit or a point.
  bool number_next() {
    skip_separators();
    if (at_ >= text_.size()) return false;
    const char c = text_[at_];
    return std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+';
  }
  char next_char() const { return text_[at_]; }
  void advance() { ++at_; }
  std::size_t position() const { return at_; }

  double number() {
    if (!number_next()) fail("a number is missing");
    std::size_t begin = at_;
    if (text_[begin] == '+') ++begin;  // from_chars takes '-' but not '+'
    // from_chars would also read "inf" and "nan": SVG has only digits here.
    const std::size_t digit = begin < text_.size() && text_[begin] == '-' ? begin + 1 : begin;
    if (digit >= text_.size() || !(std::isdigit(static_cast<unsigned char>(text_[digit])) || text_[digit] == '.')) {
      fail("a number is malformed");
    }
    double value = 0.0;
    const auto [end, error] = std::from_chars(text_.data() + begin, text_.data() + text_.size(), value);
    if (error != std::errc() || !std::isfinite(value)) fail("a number is malformed or out of range");
    at_ = static_cast<std::size_t>(end - text_.data());
    return value;
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw SvgPathError(fmt::format("at character {} of \"{}\": {}", at_ + 1, excerpt(), what));
  }

 private:
  std::string excerpt() const {
    const std::size_t limit = 60;
    return text_.size() <= limit ? std::string(text_) : std::string(text_.substr(0, limit)) + "...";
  }
  std::string_view text_;
  std::size_t at_ = 0;
};

const char* curve_name(char command) {
  switch (std::toupper(static_cast<unsigned char>(command))) {
    case 'C':
      return "a cubic Bezier curve";
    case 'S':
      return "a smooth cubic Bezier curve";
    case 'Q':
      return "a quadratic Bezier curve";
    case 'T':
      return "a smooth quadratic Bezier curve";
    case 'A':
      return "an elliptical arc";
    default:
      return nullptr;
  }
}

}  // namespace

std::vector<SvgSubpath> parse_svg_path_data(std::string_view d) {
  PathScanner scan(d);
  std::vector<SvgSubpath> subpaths;
  Vec2 current(0.0, 0.0), start(0.0, 0.0);
  char command = 0;
  while (!scan.done()) {
    if (!scan.number_next()) {
      command = scan.next_char();
      if (const char* curve = curve_name(command)) {
        scan.fail(
            fmt::format("'{}' draws {}; only straight segments (M, L, H, V, Z) make a die outline: "
                        "replace the curve by straight segments",
                        command, curve));
      }
      if (!std::strchr("MmLlHhVvZz", command) || command == 0)
        scan.fail(fmt::format("'{}' is no path command", command));
      if (subpaths.empty() && command != 'M' && command != 'm')
        scan.fail("path data must start with a moveto (M or m)");
      scan.advance();
      if (command == 'Z' || command == 'z') {
        if (subpaths.empty()) scan.fail("a closepath comes before any moveto");
        subpaths.back().closed = true;
        current = start;
      }
      continue;
    }
    if (command == 0) scan.fail("path data must start with a moveto (M or m)");
    if (command == 'Z' || command == 'z') scan.fail("a number follows a closepath");
    const bool relative = std::islower(static_cast<unsigned char>(command));
    const Vec2 origin = relative ? current : Vec2(0.0, 0.0);
    Vec2 next = current;
    switch (std::toupper(static_cast<unsigned char>(command))) {
      case 'M':
      case 'L': {
        const double x = scan.number();
        next = origin + Vec2(x, scan.number());
        break;
      }
      case 'H':
        next.x() = (relative ? current.x() : 0.0) + scan.number();
        break;
      case 'V':
        next.y() = (relative ? current.y() : 0.0) + scan.number();
        break;
    }
    if (command == 'M' || command == 'm') {
      subpaths.push_back({{next}, false});
      start = next;
      command = relative ? 'l' : 'L';  // further pairs are linetos
    } else {
      // A segment after a closepath starts a new subpath where the last one began.
      if (subpaths.back().closed) {
        subpaths.push_back({{start}, false});
      }
      subpaths.back().points.push_back(next);
    }
    current = next;
  }
  return subpaths;
}

std::vector<Vec2> parse_svg_points(std::string_view points) {
  const std::vector<double> numbers = parse_svg_numbers(points);
  if (numbers.size() % 2 != 0) {
    throw SvgPathError(
        fmt::format("the point list has an odd count of numbers ({}); each point is a pair x,y", numbers.size()));
  }
  std::vector<Vec2> result;
  for (std::size_t i = 0; i < numbers.size(); i += 2) result.emplace_back(numbers[i], numbers[i + 1]);
  return result;
}

std::vector<double> parse_svg_numbers(std::string_view text) {
  PathScanner scan(text);
  std::vector<double> numbers;
  while (!scan.done()) numbers.push_back(scan.number());
  return numbers;
}

}  // namespace diefill::geometry
