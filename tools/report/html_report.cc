#include "tools/report/html_report.h"

#include <map>
#include <sstream>
#include <utility>

#include "planner/deduction.h"
#include "tools/base/constants.h"
#include "tools/base/number_format.h"

namespace asmv::report {
namespace {

// Edge colours of the precedence graph by reason, and the legend's words for them.
struct ReasonStyle {
  const char* reason;
  const char* colour;
  const char* meaning;
};
constexpr ReasonStyle kReasonStyles[] = {
    {"mate", "#1f77b4", "mate: the later part is placed onto a frame of the earlier one"},
    {"part-sweep", "#d62728",
     "part-sweep: the earlier part's path passes through where the later one stands"},
    {"robot-sweep", "#9467bd",
     "robot-sweep: placing the earlier part, the arm or gripper passes through where the later one "
     "stands"},
    {"given", "#2ca02c", "given: stated in a precedence file"},
    {"workstation", "#7f7f7f", "workstation: the first part stands on it"},
};
constexpr const char* kImpliedColour = "#aaaaaa";

const char* ReasonColour(const std::string& reason) {
  for (const ReasonStyle& style : kReasonStyles) {
    if (reason == style.reason) return style.colour;
  }
  return kImpliedColour;
}

// A DOT quoted string: backslashes and quotes escaped (Graphviz escapes XML itself).
std::string DotQuoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + '"';
}

// P0 for the workstation, Pk for the k-th part in taught order.
int PartIndexOf(const Json& plan, const std::string& name) {
  if (name == "workstation") return 0;
  const Json& parts = plan["parts"];
  for (size_t k = 0; k < parts.size(); ++k) {
    if (parts[k] == name) return static_cast<int>(k) + 1;
  }
  return 0;
}

std::string Text(const Json& value) {
  if (value.is_null()) return "";
  if (value.is_string()) return value.get<std::string>();
  if (value.is_number_float()) return Shortest(value.get<double>());
  return value.dump();
}

std::string Escaped(const Json& value) { return HtmlEscape(Text(value)); }

std::string SequenceWords(const Json& sequence) {
  std::string out;
  for (const Json& part : sequence) out += (out.empty() ? "" : " ") + part.get<std::string>();
  return out;
}

std::string EvidenceWords(const Json& constraint) {
  if (constraint["kind"] == "implied") return "implied via " + constraint["via"].get<std::string>();
  const Json& evidence = constraint["evidence"];
  if (!evidence.contains("detail")) return "the first part stands on the workstation";
  std::string out = evidence["detail"].get<std::string>();
  if (evidence.contains("moving_body")) {
    const auto& p = evidence["point_m"];
    out += "; " + evidence["moving_body"].get<std::string>() + " at sample " +
           Text(evidence["sample"]) + " (t = " + Trimmed(evidence["time_s"].get<double>(), 3) +
           " s), depth " + Trimmed(evidence["depth_m"].get<double>() * kMmPerM, 3) + " mm at (" +
           Trimmed(p[0].get<double>() * kMmPerM, 1) + ", " +
           Trimmed(p[1].get<double>() * kMmPerM, 1) + ", " +
           Trimmed(p[2].get<double>() * kMmPerM, 1) + ") mm";
  }
  return out;
}

constexpr std::pair<const char*, const char*> kSections[] = {{"summary", "summary"},
                                                             {"matrix", "deduction matrix"},
                                                             {"precedence", "precedence graph"},
                                                             {"constraints", "constraints"},
                                                             {"sequences-heading", "sequences"},
                                                             {"filmstrips", "filmstrips"},
                                                             {"files", "files"}};

// The scene's folder name ("die-set" for .../die-set/scene.yaml), else its file name.
std::string SceneName(const std::string& path) {
  std::string rest = path;
  const std::string file = "/scene.yaml";
  if (rest.size() > file.size() &&
      rest.compare(rest.size() - file.size(), file.size(), file) == 0) {
    rest.resize(rest.size() - file.size());
  }
  return rest.substr(rest.find_last_of('/') + 1);
}

constexpr const char* kStyle = R"(<style>
body{font-family:sans-serif;margin:1.5em auto;max-width:1200px;padding:0 1em;color:#222}
h1{font-size:1.5em}h2{font-size:1.2em;margin-top:1.6em;border-bottom:1px solid #ccc}
table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #ccc;padding:2px 8px;text-align:left}
th{background:#f0f0f0}table.matrix td{text-align:center;min-width:2.5em}
table.matrix td.direct{background:#dbe9f6}table.matrix td.implied{background:#f4f4f4}
th.sort{cursor:pointer}.valid{color:#1a7f37}.failed{color:#c62828;font-weight:bold}
.swatch{display:inline-block;width:2.5em;height:0;border-top:3px solid;vertical-align:middle;margin-right:.5em}
.strip{display:flex;flex-wrap:wrap;gap:6px}.strip figure{margin:0}.strip figcaption{font-size:.85em}
.strip figure.fail img{outline:3px solid #c62828}img{max-width:100%}.strip img{max-width:none}
.strip p.caption{max-width:480px;font-size:.8em;margin:2px 0}
</style>
)";

// Sorting by a column (numbers by value, ranks of any length by length then digits) and
// paging of the sequence table.
constexpr const char* kTableScript = R"(<script>
(function(){
var table=document.getElementById('sequences');if(!table)return;
var body=table.tBodies[0],per=+table.getAttribute('data-per-page'),page=0,order=[0,1];
var rows=Array.prototype.slice.call(body.rows);
function pages(){return Math.max(1,Math.ceil(rows.length/per));}
function show(){
  for(var k=0;k<rows.length;++k)rows[k].style.display=(Math.floor(k/per)===page)?'':'none';
  document.getElementById('page').textContent='page '+(page+1)+' of '+pages();}
function key(row,c){return row.cells[c].getAttribute('data-key')||row.cells[c].textContent;}
function cmp(a,b){var n=/^-?[0-9]+$/;
  if(n.test(a)&&n.test(b)){if(a.length!==b.length)return a.length-b.length;}
  return a<b?-1:a>b?1:0;}
var heads=table.tHead.rows[0].cells;
for(var c=0;c<heads.length;++c)(function(c){heads[c].onclick=function(){
  order=[c,order[0]===c?-order[1]:1];
  rows.sort(function(x,y){return order[1]*cmp(key(x,c),key(y,c))||(+x.cells[0].textContent-+y.cells[0].textContent);});
  for(var k=0;k<rows.length;++k)body.appendChild(rows[k]);page=0;show();};})(c);
document.getElementById('prev').onclick=function(){if(page>0){--page;show();}};
document.getElementById('next').onclick=function(){if(page+1<pages()){++page;show();}};
show();})();
window.addEventListener('load',function(){
var images=document.images;
for(var k=0;k<images.length;++k)images[k].setAttribute('data-natural-size',images[k].naturalWidth+'x'+images[k].naturalHeight);
document.documentElement.setAttribute('data-loaded','yes');});
</script>
)";

void Summary(const HtmlReportInput& in, std::ostream& out) {
  const Json& summary = in.summary;
  out << "<h2 id=\"summary\">Summary</h2>\n<table class=\"summary\">\n";
  const auto line = [&out](const std::string& what, const std::string& value) {
    out << "<tr><th>" << what << "</th><td>" << value << "</td></tr>\n";
  };
  line("scene", Escaped(summary["scene"]));
  line("parts", std::to_string(in.plan["parts"].size()));
  line("feasible sequences", Escaped(summary["feasible_sequences"]));
  line("selection", Escaped(summary["selection"]));
  if (summary.contains("not_listed")) {
    line("sequences checked", Escaped(summary["feasible_sequences"]) +
                                  ", every one through the lattice, not listed (" +
                                  Escaped(summary["not_listed"]) + ")");
  } else {
    line("sequences checked", Escaped(summary["sequences_checked"]));
  }
  std::string counts;
  for (const auto& [verdict, count] : summary["counts"].items()) {
    counts += (counts.empty() ? "" : ", ") + Escaped(count) + " " + HtmlEscape(verdict);
  }
  line("checked, by verdict", counts);
  if (summary.contains("all_feasible_counts")) {
    std::string all;
    for (const auto& [verdict, count] : summary["all_feasible_counts"].items()) {
      all += (all.empty() ? "" : ", ") + Escaped(count) + " " + HtmlEscape(verdict);
    }
    line("every feasible sequence, by verdict", all);
    line("lattice", Escaped(summary["lattice_subassemblies"]) + " subassemblies, " +
                        Escaped(summary["lattice_transitions"]) + " placements");
  }
  const Json& taught = summary["taught"];
  line("taught sequence", taught["verdict"] == "valid"
                              ? std::string("valid")
                              : Escaped(taught["verdict"]) + " at step " + Escaped(taught["step"]) +
                                    " (" + Escaped(taught["part"]) +
                                    "): " + Escaped(taught["cause"]));
  line("geometric checks", Escaped(in.plan["geometric_checks"]) + " (" +
                               Escaped(in.plan["inferred"]) + " cells inferred)");
  line("subassemblies settled", Escaped(summary["subassemblies_settled"]) + " (" +
                                    Escaped(summary["physics_steps"]) + " physics steps)");
  out << "</table>\n";
  // The one part that differs between runs of the same scene: run.json.
  out << "<!-- run.json -->\n<table class=\"timings\">\n";
  std::string phases;
  for (const auto& [phase, seconds] : in.run["timings_s"].items()) {
    phases += (phases.empty() ? "" : ", ") + HtmlEscape(phase) + " " +
              Trimmed(seconds.get<double>(), 2) + " s";
  }
  line("wall time", phases);
  line("jobs", Escaped(in.run["jobs"]));
  out << "</table>\n<!-- /run.json -->\n";
}

void Matrix(const Json& plan, std::ostream& out) {
  const Json& matrix = plan["matrix"];
  const int n = static_cast<int>(matrix.size());
  out << "<h2 id=\"matrix\">Deduction matrix</h2>\n<table class=\"matrix\" "
         "id=\"deduction-matrix\">\n"
         "<thead><tr><th>M</th>";
  for (int j = 1; j <= n; ++j) out << "<th>P" << j << "</th>";
  out << "</tr></thead>\n<tbody>\n";
  for (int i = 0; i < n; ++i) {
    out << "<tr><th>P" << i << "</th>";
    for (int j = 1; j <= n; ++j) {
      const int v = matrix[i][j - 1].get<int>();
      const char* kind = v == planner::kDirect    ? " class=\"direct\""
                         : v == planner::kImplied ? " class=\"implied\""
                                                  : "";
      out << "<td data-i=\"" << i << "\" data-j=\"" << j << "\"" << kind << ">"
          << (v == planner::kUnset ? std::string() : std::to_string(v)) << "</td>";
    }
    out << "</tr>\n";
  }
  out << "</tbody></table>\n<p>P0 = workstation";
  for (size_t k = 0; k < plan["parts"].size(); ++k)
    out << ", P" << k + 1 << " = " << Escaped(plan["parts"][k]);
  out << ". 1 direct, -1 implied, 0 none.</p>\n";
}

void Graph(const HtmlReportInput& in, std::ostream& out) {
  out << "<h2 id=\"precedence\">Precedence graph</h2>\n";
  if (in.precedence_svg.empty()) {
    out << "<p>Not drawn.</p>\n";
    return;
  }
  out << "<p><img id=\"precedence-graph\" src=\"" << HtmlEscape(in.precedence_svg)
      << "\" alt=\"precedence graph\"></p>\n<ul class=\"legend\">\n";
  for (const ReasonStyle& style : kReasonStyles) {
    out << "<li><span class=\"swatch\" style=\"border-color:" << style.colour << "\"></span>"
        << style.meaning << "</li>\n";
  }
  out << "<li><span class=\"swatch\" style=\"border-color:" << kImpliedColour
      << ";border-top-style:dashed\"></span>implied: follows from the direct ones</li>\n</ul>\n";
}

void Constraints(const HtmlReportInput& in, std::ostream& out) {
  out << "<h2 id=\"constraints\">Constraints</h2>\n<table class=\"constraints\">\n"
         "<thead><tr><th>before</th><th>after</th><th>kind</th><th>reason</th><th>evidence</th>"
         "<th>picture</th></tr></thead>\n<tbody>\n";
  const Json& constraints = in.plan["constraints"];
  for (size_t k = 0; k < constraints.size(); ++k) {
    const Json& c = constraints[k];
    out << "<tr><td>" << Escaped(c["before"]) << "</td><td>" << Escaped(c["after"]) << "</td><td>"
        << Escaped(c["kind"]) << "</td><td>" << Escaped(c["reason"]) << "</td><td>"
        << HtmlEscape(EvidenceWords(c)) << "</td><td>";
    if (k < in.constraint_images.size() && !in.constraint_images[k].empty()) {
      out << "<img src=\"" << HtmlEscape(in.constraint_images[k]) << "\" width=\"240\" alt=\""
          << Escaped(c["before"]) << " and " << Escaped(c["after"]) << "\">";
    }
    out << "</td></tr>\n";
  }
  out << "</tbody></table>\n";
}

void Sequences(const HtmlReportInput& in, std::ostream& out) {
  out << "<h2 id=\"sequences-heading\">Sequences</h2>\n<p><button id=\"prev\">previous</button> "
         "<span id=\"page\"></span> <button id=\"next\">next</button> (click a heading to "
         "sort)</p>\n"
         "<table class=\"sequences\" id=\"sequences\" data-per-page=\""
      << kHtmlRowsPerPage
      << "\">\n<thead><tr><th class=\"sort\">#</th><th class=\"sort\">rank</th><th class=\"sort\">"
         "verdict</th><th class=\"sort\">step</th><th class=\"sort\">part</th><th class=\"sort\">"
         "cause</th><th class=\"sort\">sequence</th></tr></thead>\n<tbody>\n";
  for (size_t k = 0; k < in.rows.size(); ++k) {
    const Json& row = in.rows[k];
    const bool valid = row["verdict"] == "valid";
    out << "<tr class=\"sequence\"><td>" << k << "</td><td>" << Escaped(row["rank"])
        << "</td><td class=\"" << (valid ? "valid" : "failed") << "\">" << Escaped(row["verdict"])
        << "</td><td>" << Escaped(row["step"]) << "</td><td>" << Escaped(row["part"]) << "</td><td>"
        << Escaped(row["cause"]) << "</td><td>" << HtmlEscape(SequenceWords(row["sequence"]))
        << "</td></tr>\n";
  }
  out << "</tbody></table>\n";
}

void Filmstrips(const HtmlReportInput& in, std::ostream& out) {
  out << "<h2 id=\"filmstrips\">Filmstrips</h2>\n";
  if (in.filmstrips.empty()) out << "<p>None drawn.</p>\n";
  for (const HtmlFilmstrip& strip : in.filmstrips) {
    const Json& row = in.rows.at(strip.row);
    const bool valid = row["verdict"] == "valid";
    out << "<h3>#" << strip.row << (row["rank"].is_null() ? "" : ", rank " + Escaped(row["rank"]))
        << ": <span class=\"" << (valid ? "valid" : "failed") << "\">" << Escaped(row["verdict"])
        << "</span></h3>\n<p>" << HtmlEscape(SequenceWords(row["sequence"]));
    if (!valid)
      out << "<br>step " << Escaped(row["step"]) << " (" << Escaped(row["part"])
          << "): " << Escaped(row["cause"]);
    out << "</p>\n<div class=\"strip\">\n";
    for (size_t s = 0; s < strip.images.size(); ++s) {
      const bool fails = !valid && row["step"] == s;
      const std::string caption = s < strip.captions.size() ? strip.captions[s] : "";
      // A fixed height: the frame of an unstable step holds two views side by side.
      out << "<figure" << (fails ? " class=\"fail\"" : "") << "><img src=\""
          << HtmlEscape(strip.images[s]) << "\" height=\"180\" alt=\"step " << s << "\""
          << (caption.empty() ? "" : " title=\"" + HtmlEscape(caption) + "\"")
          << "><figcaption>step " << s << ": " << Escaped(row["sequence"][s])
          << (fails ? " (fails)" : "") << "</figcaption>"
          << (fails && !caption.empty() ? "<p class=\"caption\">" + HtmlEscape(caption) + "</p>" : "")
          << "</figure>\n";
    }
    out << "</div>\n";
  }
}

}  // namespace

std::string HtmlEscape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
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

std::string PrecedenceDot(const Json& plan) {
  std::ostringstream out;
  out << "digraph precedence {\n  rankdir=LR;\n"
         "  node [shape=box, style=\"rounded,filled\", fillcolor=\"#f4f4f4\", "
         "fontname=\"Helvetica\"];\n"
         "  edge [penwidth=2];\n  p0 [label=\"P0 workstation\"];\n";
  const Json& parts = plan["parts"];
  for (size_t k = 0; k < parts.size(); ++k) {
    out << "  p" << k + 1
        << " [label=" << DotQuoted("P" + std::to_string(k + 1) + " " + parts[k].get<std::string>())
        << "];\n";
  }
  for (const Json& c : plan["constraints"]) {
    out << "  p" << PartIndexOf(plan, c["before"].get<std::string>()) << " -> p"
        << PartIndexOf(plan, c["after"].get<std::string>());
    if (c["kind"] == "implied") {
      // Implied edges follow from the direct ones; they do not move the layout.
      out << " [style=dashed, penwidth=1, color=\"" << kImpliedColour << "\", constraint=false];\n";
    } else {
      out << " [color=\"" << ReasonColour(c["reason"].get<std::string>()) << "\"];\n";
    }
  }
  out << "}\n";
  return out.str();
}

std::string HtmlReport(const HtmlReportInput& in) {
  std::ostringstream out;
  const std::string scene = HtmlEscape(SceneName(Text(in.summary["scene"])));
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         // Script errors recorded where a test (or a person) can read them.
         "<script>window.onerror=function(m){var h=document.documentElement;"
         "h.setAttribute('data-errors',(h.getAttribute('data-errors')||'')+String(m)+'\\n');};</"
         "script>\n"
      << "<title>asmv report: " << scene << "</title>\n"
      << kStyle << "</head>\n<body>\n"
      << "<h1>asmv report: " << scene << "</h1>\n<p>";
  for (const auto& [anchor, words] : kSections)
    out << "<a href=\"#" << anchor << "\">" << words << "</a> ";
  out << "</p>\n";
  Summary(in, out);
  Matrix(in.plan, out);
  Graph(in, out);
  Constraints(in, out);
  Sequences(in, out);
  Filmstrips(in, out);
  out << "<h2 id=\"files\">Files</h2>\n<ul>\n";
  for (const std::string& file : in.data_files) {
    out << "<li><a href=\"" << HtmlEscape(file) << "\">" << HtmlEscape(file) << "</a></li>\n";
  }
  out << "</ul>\n" << kTableScript << "</body>\n</html>\n";
  return out.str();
}

}  // namespace asmv::report
