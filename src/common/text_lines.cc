#include "text_lines.h"

#include <fmt/format.h>

#include <fstream>
#include <iterator>

#include "pgff/common/error.h"

namespace pgff::detail {

bool LineReader::Next(DataLine& line) {
  if (!table_.Next()) return false;
  line.number = table_.line();
  line.fields = table_.Fields();
  return true;
}

double LineReader::Number(const DataLine& line, std::size_t index) const {
  // A DataLine views the reader's buffer, so it is always the current line of the table.
  (void)line;
  return table_.Number(index);
}

void AppendNumber(std::string& out, double value) {
  if (value == 0.0) value = 0.0;  // no "-0"
  fmt::format_to(std::back_inserter(out), "{}", value);
}

void WriteTextFile(const std::filesystem::path& path, std::string_view content) {
  std::ofstream stream(path, std::ios::binary | std::ios::trunc);
  if (!stream) throw RuntimeError(fmt::format("{}: cannot open the file for writing", path.string()));
  stream.write(content.data(), static_cast<std::streamsize>(content.size()));
  stream.close();
  if (!stream) throw RuntimeError(fmt::format("{}: write failed (disk full?)", path.string()));
}

}  // namespace pgff::detail
