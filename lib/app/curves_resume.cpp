#include "app/curves_resume.hpp"

#include <algorithm>
#include <stdexcept>

#include "format/file_io.hpp"
#include "format/safe_write.hpp"
#include "measure/sample.hpp"

namespace breccia {

void truncate_curves(const std::string& path, std::int64_t step) {
  std::string text;
  try {
    const auto bytes = read_file(path);
    text.assign(bytes.begin(), bytes.end());
  } catch (const std::exception&) {
    throw std::runtime_error(path + ": missing: cannot continue the test's curves");
  }
  const std::string header = sample_csv_header();
  if (text.compare(0, header.size() + 1, header + "\n") != 0)
    throw std::runtime_error(path + ": its header is not this version's curves.csv header: cannot continue it");
  const auto fields = std::count(header.begin(), header.end(), ',');
  std::size_t keep = header.size() + 1;
  std::int64_t last = -1;
  for (std::size_t at = keep; at < text.size();) {
    const std::size_t nl = text.find('\n', at);
    if (nl == std::string::npos) break;  // cut by the kill: not a row
    const std::string_view row(text.data() + at, nl - at);
    if (std::count(row.begin(), row.end(), ',') != fields)
      throw std::runtime_error(path + ": a row with another number of fields than the header: cannot continue it");
    std::int64_t s = 0;
    try {
      s = std::stoll(std::string(row.substr(0, row.find(','))));
    } catch (const std::exception&) {
      throw std::runtime_error(path + ": a row whose step is not a number: cannot continue it");
    }
    if (s >= step) break;
    if (s <= last) throw std::runtime_error(path + ": its steps are not increasing: cannot continue it");
    last = s;
    keep = nl + 1;
    at = nl + 1;
  }
  text.resize(keep);
  write_text_atomic(path, text);
}

}  // namespace breccia
