// batch.html: one self-contained page (no scripts or styles from the network) with the batch's rows.
#include <fmt/format.h>

#include <string>

#include "pgff/batch/batch_summary.h"
#include "pgff/render/report.h"

namespace pgff::batch {

namespace {


struct Column {
  const char* key;
  const char* title;
  const char* format;  ///< fmt format of a number; "" for text
};

const Column kColumns[] = {
    {"name", "log", ""},
    {"status", "status", ""},
    {"frames", "frames", "{:.0f}"},
    {"length_m", "length (m)", "{:.1f}"},
    {"duration_s", "duration (s)", "{:.1f}"},
    {"frames_per_s", "frames/s", "{:.1f}"},
    {"loops_committed", "loops committed", "{:.0f}"},
    {"degenerate_frames", "degenerate frames", "{:.0f}"},
    {"map_points", "map points", "{:.0f}"},
    {"map_residual_m", "map residual (m)", "{:.4f}"},
    {"ate_m", "ATE (m)", "{:.3f}"},
    {"error", "error", ""},
};

// A cell with its sort key in data-v: the number itself, or the text; empty cells sort last.
std::string Cell(const nlohmann::json& row, const Column& column) {
  const nlohmann::json& v = row.contains(column.key) ? row[column.key] : nlohmann::json();
  if (v.is_number()) {
    return fmt::format("<td class=\"n\" data-v=\"{}\">{}</td>", v.get<double>(),
                       fmt::format(fmt::runtime(column.format), v.get<double>()));
  }
  const std::string text = v.is_string() ? v.get<std::string>() : "";
  const std::string shown = std::string(column.key) == "name"
                                ? fmt::format("<a href=\"{0}/\">{0}</a>", render::HtmlEscape(text))
                                : render::HtmlEscape(text);
  return fmt::format("<td data-v=\"{}\">{}</td>", render::HtmlEscape(text), shown);
}

constexpr const char* kScript = R"(<script>
// Click a header to sort by it; a second click reverses. Numbers compare as numbers, blanks go last.
document.querySelectorAll('th[data-c]').forEach(function (th) {
  th.addEventListener('click', function () {
    var c = +th.dataset.c, body = document.querySelector('tbody');
    var asc = th.dataset.asc !== '1';
    document.querySelectorAll('th').forEach(function (h) { h.dataset.asc = ''; });
    th.dataset.asc = asc ? '1' : '0';
    var rows = Array.prototype.slice.call(body.rows);
    rows.sort(function (a, b) {
      var x = a.cells[c].dataset.v, y = b.cells[c].dataset.v;
      if (x === '' || y === '') return (x === '') - (y === '');
      var nx = parseFloat(x), ny = parseFloat(y);
      var r = (!isNaN(nx) && !isNaN(ny)) ? nx - ny : x.localeCompare(y);
      return asc ? r : -r;
    });
    rows.forEach(function (r) { body.appendChild(r); });
  });
});
</script>)";

}  // namespace

std::string BatchHtml(const nlohmann::json& batch) {
  std::string html =
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>pgff batch</title>\n<style>"
      "body{font-family:sans-serif}table{border-collapse:collapse}td,th{border:1px solid #ccc;"
      "padding:3px 6px}th{cursor:pointer;background:#eee}td.n{text-align:right}"
      "tr.failed,tr.stopped{background:#fee}td.t{white-space:nowrap}img{width:160px;margin:2px}</style></"
      "head><body>\n";
  html += fmt::format("<h1>pgff batch: {} logs</h1>\n<p>{}</p>\n", batch["logs"].size(),
                      render::HtmlEscape(batch.value("batch_folder", std::string())));
  html += "<table>\n<thead><tr><th>trajectory, map</th>";
  int c = 1;
  for (const Column& column : kColumns) html += fmt::format("<th data-c=\"{}\">{}</th>", c++, column.title);
  html += "</tr></thead>\n<tbody>\n";
  for (const nlohmann::json& row : batch["logs"]) {
    html += fmt::format("<tr class=\"{}\"><td class=\"t\">", render::HtmlEscape(row.value("status", std::string())));
    for (const char* key : {"thumbnail", "map_thumbnail"}) {
      if (!row.contains(key) || !row[key].is_string()) continue;
      html += fmt::format("<a href=\"{0}\"><img src=\"{0}\" alt=\"{1}\"></a>",
                          render::HtmlEscape(row[key].get<std::string>()), key);
    }
    html += "</td>";
    for (const Column& column : kColumns) html += Cell(row, column);
    html += "</tr>\n";
  }
  html += "</tbody></table>\n";
  html += kScript;
  html += "\n</body></html>\n";
  return html;
}

}  // namespace pgff::batch
