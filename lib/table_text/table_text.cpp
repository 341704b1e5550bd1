#include "table_text.hpp"

#include <cstddef>
#include <sstream>
#include <vector>

namespace table_text {
namespace {

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

std::string join_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

// The section a header line opens ("[landing]  # ..." -> "landing"), or false.
bool header_name(const std::string& line, std::string& name) {
  const std::size_t p = line.find_first_not_of(" \t");
  if (p == std::string::npos || line[p] != '[') return false;
  const std::size_t q = line.find(']', p);
  if (q == std::string::npos) return false;
  name = line.substr(p + 1, q - p - 1);
  return true;
}

// True if the line assigns `key` ("key = ...", any blanks around '=').
bool assigns(const std::string& line, const std::string& key) {
  const std::size_t p = line.find_first_not_of(" \t");
  if (p == std::string::npos || line.compare(p, key.size(), key) != 0) return false;
  const std::size_t q = line.find_first_not_of(" \t", p + key.size());
  return q != std::string::npos && line[q] == '=';
}

bool is_blank_or_comment(const std::string& line) {
  const std::size_t p = line.find_first_not_of(" \t");
  return p == std::string::npos || line[p] == '#';
}

// Lines [begin, end) of the section called name ("" = the root); false if absent.
bool section_span(const std::vector<std::string>& lines, const std::string& name, std::size_t& begin,
                  std::size_t& end) {
  bool inside = name.empty();
  bool found = name.empty();
  begin = 0;
  end = lines.size();
  for (std::size_t i = 0; i < lines.size(); ++i) {
    std::string h;
    if (!header_name(lines[i], h)) continue;
    if (inside) {
      end = i;
      return true;
    }
    if (h == name) {
      inside = found = true;
      begin = i + 1;
    }
  }
  return found;
}

// Replaces `key` within [begin, end), or inserts it after the span's last key line.
void put_in_span(std::vector<std::string>& lines, std::size_t begin, std::size_t end, const std::string& key,
                 const std::string& line) {
  std::size_t after = begin;
  for (std::size_t i = begin; i < end; ++i) {
    if (assigns(lines[i], key)) {
      lines[i] = line;
      return;
    }
    if (!is_blank_or_comment(lines[i])) after = i + 1;
  }
  lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(after), line);
}

}  // namespace

void set_key(std::string& toml, const std::string& key, const std::string& value) {
  std::vector<std::string> lines = split_lines(toml);
  std::size_t root_begin = 0, root_end = 0;
  section_span(lines, "", root_begin, root_end);
  const std::size_t dot = key.find('.');
  if (dot == std::string::npos) {
    put_in_span(lines, root_begin, root_end, key, key + " = " + value);
    toml = join_lines(lines);
    return;
  }
  const std::string section = key.substr(0, dot), name = key.substr(dot + 1);
  for (std::size_t i = root_begin; i < root_end; ++i) {
    if (!assigns(lines[i], key)) continue;
    lines[i] = key + " = " + value;  // written dotted at the root: keep it there
    toml = join_lines(lines);
    return;
  }
  std::size_t begin = 0, end = 0;
  if (section_span(lines, section, begin, end)) {
    put_in_span(lines, begin, end, name, name + " = " + value);
  } else if (root_end == lines.size()) {
    put_in_span(lines, root_begin, root_end, key, key + " = " + value);  // a file without sections
  } else {
    lines.push_back("");
    lines.push_back("[" + section + "]");
    lines.push_back(name + " = " + value);
  }
  toml = join_lines(lines);
}

}  // namespace table_text
