// Counting in the text views (SVG, HTML, reports) of the pipeline tests.
#pragma once

#include <cstddef>
#include <string>

namespace animopt::test_text {

// How often `what` occurs in `text` (overlapping occurrences counted).
inline size_t occurrences(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace animopt::test_text
