#include "cdpm/design/html_document.h"

#include <algorithm>
#include <cctype>

#include "cdpm/design/svg_plot.h"
#include "cdpm/runtime/demand.h"

namespace cdpm {
namespace {

// Numbers (with an optional unit) align right, text left; PASS and FAIL are coloured.
std::string CellClass(const std::string& cell) {
  if (cell == "PASS") return " class=\"pass\"";
  if (cell == "FAIL") return " class=\"fail\"";
  const bool numeric = !cell.empty() && cell.size() < 28 &&
                       (std::isdigit(static_cast<unsigned char>(cell[0])) || cell[0] == '-' ||
                        cell[0] == '+' || cell[0] == '.' || cell == "n/a" || cell == "inf");
  return numeric ? " class=\"num\"" : "";
}

}  // namespace

HtmlDocument::HtmlDocument(std::string title) : title_(std::move(title)) {}

void HtmlDocument::Heading(const std::string& text, int level) {
  level = std::clamp(level, 1, 4);
  const std::string tag = "h" + std::to_string(level);
  body_ += "<" + tag + ">" + XmlEscape(text) + "</" + tag + ">\n";
}

void HtmlDocument::Paragraph(const std::string& text) { body_ += "<p>" + XmlEscape(text) + "</p>\n"; }

void HtmlDocument::Raw(const std::string& html) { body_ += html + "\n"; }

void HtmlDocument::Figure(const std::string& svg, const std::string& caption) {
  body_ += "<figure>\n" + svg + "<figcaption>" + XmlEscape(caption) + "</figcaption>\n</figure>\n";
}

void HtmlDocument::Table(const std::vector<std::string>& header,
                         const std::vector<std::vector<std::string>>& rows,
                         const std::string& caption) {
  body_ += "<table>\n";
  if (!caption.empty()) body_ += "<caption>" + XmlEscape(caption) + "</caption>\n";
  body_ += "<thead><tr>";
  for (const auto& h : header) body_ += "<th>" + XmlEscape(h) + "</th>";
  body_ += "</tr></thead>\n<tbody>\n";
  for (const auto& row : rows) {
    CDPM_DEMAND(row.size() == header.size());
    body_ += "<tr>";
    for (const auto& cell : row) body_ += "<td" + CellClass(cell) + ">" + XmlEscape(cell) + "</td>";
    body_ += "</tr>\n";
  }
  body_ += "</tbody>\n</table>\n";
}

std::string HtmlDocument::Render() const {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
         XmlEscape(title_) +
         "</title>\n<style>\n"
         "body { font-family: 'DejaVu Sans', Arial, Helvetica, sans-serif; font-size: 15px;"
         " line-height: 1.45; max-width: 1000px; margin: 24px auto; padding: 0 16px; color: #222; }\n"
         "h1 { font-size: 26px; } h2 { font-size: 20px; margin-top: 32px; border-bottom: 1px solid #ccc; }\n"
         "figure { margin: 16px 0; } figcaption { font-size: 14px; color: #444; margin-top: 4px; }\n"
         "table { border-collapse: collapse; margin: 12px 0; font-size: 14px; }\n"
         "caption { text-align: left; font-weight: bold; padding-bottom: 4px; }\n"
         "th, td { border: 1px solid #bbb; padding: 4px 9px; text-align: left; vertical-align: top; }\n"
         "th { background: #f0f0f0; } td.num { text-align: right; }\n"
         ".pass { color: #1a7f37; font-weight: bold; } .fail { color: #c62828; font-weight: bold; }\n"
         "code { background: #f4f4f4; padding: 1px 4px; }\n"
         "</style>\n</head>\n<body>\n<h1>" +
         XmlEscape(title_) + "</h1>\n" + body_ + "</body>\n</html>\n";
}

}  // namespace cdpm
