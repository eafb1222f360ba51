#pragma once
/// A net as an SVG diagram, laid out by Graphviz's `dot` in-process (libgvc, libcgraph) when the
/// report is written, so that the browser only draws it. Nodes carry `id`s and classes the page's
/// script uses: `PREFIX-NET-NODE` ids, `kind-*`, `sev-*`, `unreachable`, `dead`, and links
/// `#net-K` to the diagram of a node's model (drill-down).

#include <string>
#include <string_view>

#include "reports/html/report_data.h"

namespace lr::html {

/// The `<svg>` element (no XML prologue) of `net`, number `net_index` in the report.
std::string NetSvg(const NetGraph& net, int net_index, std::string_view id_prefix);

}  // namespace lr::html
