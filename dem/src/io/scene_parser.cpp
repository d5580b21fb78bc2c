// Scene file (TOML) -> Scene. Every key is documented in docs/scene-format.md.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fiberdem/io/scene_io.hpp"
#include "io/scene_sections.hpp"
#include "fiberdem/io/toml_reader.hpp"

namespace fiberdem {

std::string nearest_key(const std::string& key, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(3, key.size() / 3) + 1;
  for (const auto& c : candidates) {
    std::vector<std::size_t> prev(c.size() + 1), cur(c.size() + 1);
    for (std::size_t j = 0; j <= c.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= key.size(); ++i) {
      cur[0] = i;
      for (std::size_t j = 1; j <= c.size(); ++j) {
        const std::size_t sub = prev[j - 1] + (key[i - 1] == c[j - 1] ? 0 : 1);
        cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
      }
      std::swap(prev, cur);
    }
    if (prev[c.size()] < best_d) {
      best_d = prev[c.size()];
      best = c;
    }
  }
  return best;
}

namespace {

using io::TableReader;

void apply_override(toml::table& root, const std::string& spec, const std::string& file) {
  if (spec.find('\0') != std::string::npos) throw InputError("--set: a NUL byte is not allowed");
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set " + spec + ": expected key.path=value");
  const std::string path = spec.substr(0, eq);
  std::string value = spec.substr(eq + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error& e) {
    // A bare word is a string; anything else that is not a TOML value (an
    // unbalanced quote, a stray bracket) is refused with toml++'s reason.
    const bool bare = value.find_first_of("\"'[]{}\\\n\r#=,") == std::string::npos;
    if (!bare)
      throw InputError("--set " + spec + ": the value is not a TOML value (" + std::string(e.description()) +
                       "); quote strings as key=\"text\"");
    try {
      parsed = toml::parse("v = \"" + value + "\"");
    } catch (const toml::parse_error& e2) {  // e.g. invalid UTF-8 (found by scene_fuzz)
      throw InputError("--set " + spec + ": the value is not a TOML value (" + std::string(e2.description()) + ")");
    }
  }
  // Walk the path; numeric segments index arrays of tables.
  toml::node* cur = &root;
  std::size_t pos = 0;
  std::string seg;
  std::vector<std::string> segs;
  std::istringstream is(path);
  while (std::getline(is, seg, '.')) segs.push_back(seg);
  for (std::size_t i = 0; i + 1 < segs.size(); ++i) {
    const std::string& s = segs[i];
    if (auto* t = cur->as_table()) {
      if (!t->contains(s)) t->insert(s, toml::table{});
      cur = t->get(s);
    } else if (auto* a = cur->as_array()) {
      std::size_t idx = 0;
      try {
        idx = std::stoul(s);
      } catch (...) {
        throw InputError("--set " + spec + ": '" + s + "' must be an array index");
      }
      if (idx >= a->size())
        throw InputError("--set " + spec + ": index " + s + " out of range (" + file + " has " +
                         std::to_string(a->size()) + ")");
      cur = a->get(idx);
    }
    (void)pos;
  }
  auto* t = cur->as_table();
  if (!t) throw InputError("--set " + spec + ": '" + path + "' does not name a table entry");
  t->insert_or_assign(segs.back(), *parsed.get("v"));
}

// file:line of the value a SceneIssue key path ("walls[0].motion[1].duration")
// names, or of the nearest enclosing table or array that the file holds. A
// value set by --set has no line: "file (--set)".
std::string locate(const toml::table& root, const std::string& key, const std::string& file) {
  const toml::node* cur = &root;
  const toml::node* found = nullptr;
  std::istringstream is(key);
  std::string seg;
  while (cur && std::getline(is, seg, '.')) {
    const auto br = seg.find('[');
    const std::string name = seg.substr(0, br);
    const toml::table* t = cur->as_table();
    cur = t ? t->get(name) : nullptr;
    if (cur) found = cur;
    std::size_t pos = br;
    while (cur && pos != std::string::npos) {
      const std::size_t close = seg.find(']', pos);
      const std::size_t idx = std::stoul(seg.substr(pos + 1, close - pos - 1));
      const toml::array* a = cur->as_array();
      cur = a && idx < a->size() ? a->get(idx) : nullptr;
      if (cur) found = cur;
      pos = seg.find('[', close);
    }
  }
  // Fibers past the file's [[fibers]] were placed by [packing].
  if (!found || (found == root.get("fibers") && key.rfind("fibers[", 0) == 0))
    if (const toml::node* p = root.get("packing"); p && key.rfind("fibers[", 0) == 0) found = p;
  if (!found) return file;
  const auto& src = found->source();
  if (!src.path || *src.path != file || src.begin.line == 0) return file + " (--set)";
  return file + ":" + std::to_string(src.begin.line);
}

[[noreturn]] void throw_issue(const toml::table& root, const SceneIssue& issue, const std::string& file) {
  throw InputError(locate(root, issue.key, file) + ": " + issue.text());
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& source_name,
                  const std::vector<std::string>& overrides) {
  // A NUL byte is never valid TOML, and toml++ 3.3 asserts on one inside a
  // table header (found by scene_fuzz): refuse it first, with its line.
  if (const auto nul = text.find('\0'); nul != std::string::npos) {
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(nul), '\n');
    throw InputError(source_name + ":" + std::to_string(line) + ": TOML syntax error: a NUL byte (U+0000) is not allowed");
  }
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << source_name << ":" << e.source().begin.line << ":" << e.source().begin.column
       << ": TOML syntax error: " << e.description();
    throw InputError(os.str());
  }
  for (const auto& o : overrides) apply_override(root, o, source_name);

  Scene scene;
  scene.source = source_name;
  TableReader top(root, "", source_name);
  top.allow({"simulation", "stop", "output", "materials", "fibers", "fixed", "loads", "contact",
             "walls", "packing", "title", "description"});
  top.reject_unknown();
  io::read_simulation(top, scene);
  io::read_materials(top, scene);
  io::read_fibers(top, scene);
  io::read_constraints(top, scene);
  io::read_contact_and_walls(top, scene);
  io::read_packing(top, scene);
  // The rules of every scene (also those built in code), with file:line added.
  if (const auto issue = scene.validate()) throw_issue(root, *issue, source_name);
  io::place_packing(top, scene);
  if (const auto issue = scene.check_initial_state()) throw_issue(root, *issue, source_name);
  return scene;
}

Scene load_scene(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  return parse_scene(read_scene_file(file), file.string(), overrides);
}

std::string read_scene_file(const std::filesystem::path& file) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto st = fs::status(file, ec);
  if (fs::exists(st) && !fs::is_regular_file(st))
    throw InputError(file.string() + ": not a scene file (" +
                     (fs::is_directory(st) ? "a directory" : "not a regular file") + ")");
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open scene file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  // An empty or comment-only file (a truncated copy, the wrong file) is not a
  // scene, even though every key has a default.
  bool has_content = false;
  std::istringstream lines(text);
  for (std::string l; !has_content && std::getline(lines, l);) {
    const auto b = l.find_first_not_of(" \t\r\xef\xbb\xbf");
    has_content = b != std::string::npos && l[b] != '#';
  }
  if (!has_content) throw InputError(file.string() + ": empty scene file (no keys, only comments or blanks)");
  return text;
}

void validate_time_step(const Scene& scene, double critical_dt) {
  if (scene.allow_unstable_dt || !(critical_dt > 0.0) || !std::isfinite(critical_dt)) return;
  if (scene.dt > critical_dt) {
    std::ostringstream os;
    os << scene.source << ": simulation.dt = " << scene.dt
       << ": exceeds the critical time step estimate " << critical_dt << " s (ratio "
       << scene.dt / critical_dt
       << ")" << (scene.dt_from_quality ? " (the dt of simulation.quality = \"" + scene.quality + "\")" : "")
       << "; lower it or set simulation.allow_unstable_dt = true";
    throw InputError(os.str());
  }
}

}  // namespace fiberdem
