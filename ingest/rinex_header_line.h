#pragma once
// Formatting shared by the RINEX writers (rinex_nav_writer, rinex_obs_writer).

#include <cstddef>
#include <string>

namespace ogns::ingest::rinex {

// Header line: 60 columns of content, the label as A20 in columns 61-80
// (RINEX 3.05 Sec. 5 and its header tables), blank-padded to 80 columns.
inline std::string headerLine(std::string body, const char* label) {
  body.resize(60, ' ');
  std::string l(label);
  l.resize(20, ' ');
  return body + l + '\n';
}

// `s` cut or blank-padded to `w` columns.
inline std::string pad(std::string s, std::size_t w) {
  s.resize(w, ' ');
  return s;
}

}  // namespace ogns::ingest::rinex
