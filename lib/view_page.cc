// The viewer's page: the embedded template filled with the episode data.
#include "lib/view_page.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <utility>
#include <vector>

#include "lib/trajectory_lines.h"
#include "lib/view_template.h"  // generated from lib/view/ (cmake/EmbedText.cmake)

namespace fullcycle::lib {
namespace {

// The template's markers ("@NAME@"), each replaced by its text, in one pass over the template
// (so that a marker inside an inserted text stays as it is).
std::string Fill(std::string_view page,
                 const std::vector<std::pair<std::string, std::string>>& values) {
  std::string out;
  out.reserve(page.size() + [&values] {
    std::size_t extra = 0;
    for (const auto& [marker, text] : values) extra += text.size();
    return extra;
  }());
  std::size_t pos = 0;
  while (pos < page.size()) {
    std::size_t best = std::string_view::npos;
    const std::pair<std::string, std::string>* found = nullptr;
    for (const auto& value : values) {
      const std::size_t at = page.find(value.first, pos);
      if (at < best) {
        best = at;
        found = &value;
      }
    }
    if (found == nullptr) break;
    out.append(page.substr(pos, best - pos));
    out.append(found->second);
    pos = best + found->first.size();
  }
  if (pos < page.size()) out.append(page.substr(pos));
  return out;
}

}  // namespace

std::string ScriptSafeJson(const Json& data) {
  const std::string text = data.dump(-1, ' ', false, Json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '<':
        out += "\\u003c";
        break;
      case '>':
        out += "\\u003e";
        break;
      case '&':
        out += "\\u0026";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string EscapeHtml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string ViewPage(const Json& data, const std::string& title) {
  return Fill(kViewPageHtml, {{"@TITLE@", EscapeHtml(title)},
                              {"@STYLE@", std::string(kViewPageCss)},
                              {"@SCRIPT@", std::string(kViewPageJs)},
                              {"@DATA@", ScriptSafeJson(data)}});
}

void WriteFileAtomically(const std::string& path, const std::string& text) {
  const std::string temp = path + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(temp, std::ios::out | std::ios::trunc | std::ios::binary);
    if (!out) {
      throw TrajectoryFileError(path + ": cannot create the output file (" + std::strerror(errno) +
                                ")");
    }
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.flush();
    if (!out) {
      out.close();
      std::remove(temp.c_str());
      throw TrajectoryFileError(path + ": write error");
    }
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(temp.c_str());
    throw TrajectoryFileError(path + ": cannot write the output file (" + reason + ")");
  }
}

}  // namespace fullcycle::lib
