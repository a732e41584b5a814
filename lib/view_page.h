// fullcycle-view's page: one self-contained HTML file (style, script and data inline, nothing
// fetched) that plays the episodes of a ViewData. The template is lib/view/page.{html,css,js}.
#pragma once

#include <string>
#include <string_view>

#include "lib/json_text.h"

namespace fullcycle::lib {

// `data` as compact JSON text that is safe inside an HTML <script> element: every '<', '>' and
// '&' is written as \u003c, \u003e, \u0026 (inside strings, the only place JSON has them, and
// JSON.parse reads them back), so no "</script>" or "<!--" in a value can end or alter the
// element. Bytes that are not UTF-8 become U+FFFD.
std::string ScriptSafeJson(const Json& data);

// `text` safe as HTML text and attribute values (& < > " ' escaped).
std::string EscapeHtml(std::string_view text);

// The page: the template with its style, script, `title` (escaped) and `data` in place.
std::string ViewPage(const Json& data, const std::string& title);

// Writes `text` to `path` through a temporary file beside it, renamed into place (no partial
// page is ever left). Throws TrajectoryFileError naming `path`.
void WriteFileAtomically(const std::string& path, const std::string& text);

}  // namespace fullcycle::lib
