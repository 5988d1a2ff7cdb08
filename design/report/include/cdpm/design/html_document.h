#pragma once
// A self-contained HTML page (inline CSS, inline SVG figures, no scripts, no external files) built
// block by block: the report's container. Text given to Heading/Paragraph/Table is escaped;
// Raw() and the SVG of Figure() are inserted as they are.
#include <string>
#include <vector>

namespace cdpm {

class HtmlDocument final {
 public:
  explicit HtmlDocument(std::string title);

  void Heading(const std::string& text, int level = 2);  // level 1..4
  void Paragraph(const std::string& text);
  void Raw(const std::string& html);
  // An inline figure: `svg` is one <svg> element (RenderSvgLinePlot), `caption` plain text.
  void Figure(const std::string& svg, const std::string& caption);
  // A table; every row has header.size() cells (CDPM_DEMAND).
  void Table(const std::vector<std::string>& header,
             const std::vector<std::vector<std::string>>& rows, const std::string& caption = "");

  std::string Render() const;  // the whole page, UTF-8

 private:
  std::string title_;
  std::string body_;
};

}  // namespace cdpm
