#include "app/curves_resume.hpp"

#include <algorithm>
#include <memory>
#include <stdexcept>

#include "format/file_io.hpp"
#include "format/safe_write.hpp"
#include "measure/sample.hpp"

namespace breccia {

namespace {
/// Longest row believed: a row is a few hundred bytes; more without a newline
/// is not a curves.csv row (and is not read on).
constexpr std::size_t kMaxRowBytes = std::size_t{1} << 16;
constexpr std::uint64_t kBlockBytes = std::uint64_t{1} << 20;
}  // namespace

void truncate_curves(const std::string& path, std::int64_t step, const std::string& file_header) {
  std::string text;
  const std::string header = file_header.empty() ? sample_csv_header() : file_header;
  std::unique_ptr<InputFile> f;
  std::uint64_t read = 0;  // bytes of the file in `text`
  try {
    f = std::make_unique<InputFile>(path);
    const auto b = f->head(header.size() + 1);
    text.assign(b.begin(), b.end());
    read = b.size();
  } catch (const FileError& e) {
    throw std::runtime_error(std::string(e.what()) + ": missing or unreadable: cannot continue the test's curves");
  }
  if (text != header + "\n")
    throw std::runtime_error(path + ": its header is not this version's curves.csv header: cannot continue it");
  const auto fields = std::count(header.begin(), header.end(), ',');
  std::size_t keep = header.size() + 1;
  std::int64_t last = -1;
  for (std::size_t at = keep;;) {
    std::size_t nl = text.find('\n', at);
    // Only the rows before `step` are read, a block at a time.
    while (nl == std::string::npos && read < f->size() && text.size() - at <= kMaxRowBytes) {
      const std::uint64_t n = std::min(kBlockBytes, f->size() - read);
      std::vector<std::uint8_t> b;
      f->read_append(b, read, n);
      read += n;
      text.append(b.begin(), b.end());
      nl = text.find('\n', at);
    }
    if (nl != std::string::npos ? nl - at > kMaxRowBytes : text.size() - at > kMaxRowBytes)
      throw std::runtime_error(path + ": a row of more than " + std::to_string(kMaxRowBytes) +
                               " bytes: not a curves.csv row: cannot continue it");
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
