#include "lab/rig.hpp"

#include "common/text_file.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <map>
#include <regex>
#include <stdexcept>

namespace forearm::lab {
namespace {

// The session's nodes: one host runs them all (its lab owns the session).
const std::vector<std::string> kSessionNodes = {"record", "track", "acquire", "task"};
// Nodes that go with the session's nodes when a rig names them.
const std::vector<std::string> kSessionHostOnly = {"participant", "lsl-out"};

bool contains(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& x : v) out += (out.empty() ? "" : ", ") + x;
  return out;
}

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::invalid_argument(file_ + ": " + key + ": " + what);
  }

  void only_keys(const toml::table& t, const std::string& where,
                 const std::vector<std::string>& keys) const {
    for (auto&& [k, v] : t)
      if (!contains(keys, std::string(k.str())))
        fail(where.empty() ? std::string(k.str()) : where + "." + std::string(k.str()),
             "unknown key (expected one of " + joined(keys) + ")");
  }

  std::optional<std::string> text(const toml::table& t, const std::string& where,
                                  const std::string& key) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    if (!n->is_string()) fail(name(where, key), "expected a string in double quotes");
    return n->value<std::string>();
  }

  std::optional<int64_t> integer(const toml::table& t, const std::string& where,
                                 const std::string& key, int64_t lo, int64_t hi) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    if (!n->is_integer()) fail(name(where, key), fmt::format("expected an integer {}..{}", lo, hi));
    const int64_t v = *n->value<int64_t>();
    if (v < lo || v > hi) fail(name(where, key), fmt::format("expected {}..{}, got {}", lo, hi, v));
    return v;
  }

  std::optional<bool> boolean(const toml::table& t, const std::string& where,
                              const std::string& key) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    if (!n->is_boolean()) fail(name(where, key), "expected true or false");
    return n->value<bool>();
  }

  std::vector<std::string> strings(const toml::table& t, const std::string& where,
                                   const std::string& key) const {
    std::vector<std::string> out;
    const toml::node* n = t.get(key);
    if (!n) return out;
    const toml::array* a = n->as_array();
    if (!a) fail(name(where, key), "expected an array of strings, e.g. [\"a\", \"b\"]");
    for (const toml::node& e : *a) {
      if (!e.is_string()) fail(name(where, key), "expected an array of strings");
      out.push_back(*e.value<std::string>());
    }
    return out;
  }

  const toml::table* table(const toml::table& t, const std::string& key) const {
    const toml::node* n = t.get(key);
    if (!n) return nullptr;
    if (!n->is_table()) fail(key, "expected a table ([" + key + "])");
    return n->as_table();
  }

  static std::string name(const std::string& where, const std::string& key) {
    return where.empty() ? key : where + "." + key;
  }

 private:
  std::string file_;
};

// udpm://A.B.C.D:PORT[?options], a multicast group, and a ttl that reaches the other PC.
void check_lcm_url(const Reader& r, const std::string& url, size_t hosts) {
  static const std::regex form(R"(udpm://(\d+)\.(\d+)\.(\d+)\.(\d+):(\d+)(\?(.*))?)");
  std::smatch m;
  if (!std::regex_match(url, m, form))
    r.fail("lcm_url",
           "expected udpm://GROUP:PORT?ttl=N, e.g. udpm://239.255.76.67:7667?ttl=1, got '" + url +
               "'");
  const int first = std::stoi(m[1]);
  if (first < 224 || first > 239)
    r.fail("lcm_url", "expected a multicast group (224.0.0.0/4; 239.x.x.x for a lab), got " +
                          m[1].str() + "." + m[2].str() + "." + m[3].str() + "." + m[4].str());
  const int port = std::stoi(m[5]);
  if (port < 1 || port > 65535) r.fail("lcm_url", "expected a port 1..65535");
  static const std::regex ttl_re(R"((^|&)ttl=(\d+)(&|$))");
  std::smatch t;
  const std::string query = m[7];
  const int ttl = std::regex_search(query, t, ttl_re) ? std::stoi(t[2]) : 0;
  if (hosts > 1 && ttl < 1)
    r.fail("lcm_url", "expected ttl=1 for a rig of " + std::to_string(hosts) +
                          " hosts (ttl=0, LCM's default, keeps the traffic on one PC)");
}

}  // namespace

Rig parse_rig(const std::string& text, const std::string& file) {
  toml::table doc;
  try {
    doc = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw std::invalid_argument(fmt::format("{}:{}:{}: {}", file, e.source().begin.line,
                                            e.source().begin.column, e.description()));
  }
  const Reader r(file);
  r.only_keys(
      doc, "",
      {"format", "version", "name", "lcm_url", "channel_prefix", "source", "hosts", "display"});
  if (r.text(doc, "", "format").value_or("") != "forearm-rig")
    r.fail("format", "expected \"forearm-rig\"");
  if (r.integer(doc, "", "version", 1, 1).value_or(0) != 1) r.fail("version", "expected 1");

  Rig rig;
  rig.file = file;
  rig.name = r.text(doc, "", "name").value_or("");
  rig.channel_prefix = r.text(doc, "", "channel_prefix").value_or("");
  for (char c : rig.channel_prefix)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_')
      r.fail("channel_prefix",
             "expected letters, digits and '_' only, got '" + rig.channel_prefix + "'");

  const toml::table* hosts = r.table(doc, "hosts");
  if (!hosts || hosts->empty())
    r.fail("hosts",
           "expected one table per PC, e.g. [hosts.acquisition] nodes = [\"record\", "
           "\"track\", \"acquire\", \"task\", \"viz\"]");
  static const std::regex host_name(R"([A-Za-z0-9_-]+)");
  std::map<std::string, std::string> placed;  // node -> host
  for (auto&& [k, v] : *hosts) {
    RigHost h;
    h.name = std::string(k.str());
    const std::string where = "hosts." + h.name;
    if (!std::regex_match(h.name, host_name))
      r.fail(where, "expected a host name of letters, digits, '-' and '_'");
    const toml::table* t = v.as_table();
    if (!t) r.fail(where, "expected a table ([" + where + "])");
    r.only_keys(*t, where, {"nodes", "address"});
    h.nodes = r.strings(*t, where, "nodes");
    h.address = r.text(*t, where, "address").value_or("");
    if (h.nodes.empty())
      r.fail(where + ".nodes", "expected the nodes this PC runs, of " + joined(kRigNodes));
    for (const std::string& n : h.nodes) {
      if (!contains(kRigNodes, n))
        r.fail(where + ".nodes", "unknown node '" + n + "' (expected " + joined(kRigNodes) + ")");
      if (placed.count(n))
        r.fail(where + ".nodes",
               "'" + n + "' is already on host '" + placed[n] + "' (a node runs on one PC)");
      placed[n] = h.name;
    }
    rig.hosts.push_back(std::move(h));
  }
  for (const std::string& n : kSessionNodes) {
    if (!placed.count(n))
      r.fail("hosts", "no host runs '" + n + "' (every rig needs " + joined(kSessionNodes) + ")");
    if (placed[n] != placed["record"])
      r.fail("hosts." + placed[n] + ".nodes",
             "'" + n + "' must run on the host of 'record' ('" + placed["record"] +
                 "'): forearm-lab runs the session's nodes on one PC");
  }
  rig.session_host = placed["record"];
  for (const std::string& n : kSessionHostOnly)
    if (placed.count(n) && placed[n] != rig.session_host)
      r.fail("hosts." + placed[n] + ".nodes",
             "'" + n + "' must run on the session host '" + rig.session_host + "'");
  if (placed.count("viz")) rig.viz_host = placed["viz"];
  for (const RigHost& h : rig.hosts)
    if (h.name != rig.session_host && h.name != rig.viz_host)
      r.fail("hosts." + h.name, "a second PC runs the viz only (it has no 'viz')");

  rig.lcm_url = r.text(doc, "", "lcm_url").value_or("");
  if (rig.lcm_url.empty())
    r.fail("lcm_url",
           "expected the URL every PC's nodes use, e.g. "
           "\"udpm://239.255.76.67:7667?ttl=1\"");
  check_lcm_url(r, rig.lcm_url, rig.hosts.size());

  if (const toml::table* src = r.table(doc, "source")) {
    r.only_keys(*src, "source", {"kind", "args"});
    rig.source = r.text(*src, "source", "kind").value_or("");
    const std::vector<std::string> kinds = {"sim", "hid", "serial", "lsl", "replay"};
    if (!contains(kinds, rig.source))
      r.fail("source.kind", "expected one of " + joined(kinds) + ", got '" + rig.source + "'");
    rig.source_args = r.strings(*src, "source", "args");
  }

  if (const toml::table* d = r.table(doc, "display")) {
    r.only_keys(*d, "display",
                {"fullscreen", "monitor", "panel_monitor", "panel_position", "msaa"});
    rig.display.fullscreen = r.boolean(*d, "display", "fullscreen").value_or(false);
    if (auto m = r.integer(*d, "display", "monitor", 0, 15)) rig.display.monitor = int(*m);
    if (auto m = r.integer(*d, "display", "panel_monitor", 0, 15))
      rig.display.panel_monitor = int(*m);
    if (auto m = r.integer(*d, "display", "msaa", 0, 16)) rig.display.msaa = int(*m);
    if (const toml::node* p = d->get("panel_position")) {
      const toml::array* a = p->as_array();
      if (!a || a->size() != 2 || !(*a)[0].is_integer() || !(*a)[1].is_integer())
        r.fail("display.panel_position", "expected [X, Y] in pixels, e.g. [40, 40]");
      rig.display.panel_position = {int(*(*a)[0].value<int64_t>()), int(*(*a)[1].value<int64_t>())};
    }
    if (rig.viz_host.empty()) r.fail("display", "no host runs 'viz'");
  }
  return rig;
}

Rig load_rig(const std::string& path) {
  const std::optional<std::string> text = read_text_file(path);
  if (!text) throw std::invalid_argument(path + ": cannot open the rig file");
  return parse_rig(*text, path);
}

const RigHost& rig_host(const Rig& rig, const std::string& name) {
  std::vector<std::string> names;
  for (const RigHost& h : rig.hosts) names.push_back(h.name);
  if (name.empty()) {
    if (rig.hosts.size() == 1) return rig.hosts.front();
    throw std::invalid_argument("--rig " + rig.file + " has " + std::to_string(names.size()) +
                                " hosts (" + joined(names) + "): name this PC's with --host NAME");
  }
  for (const RigHost& h : rig.hosts)
    if (h.name == name) return h;
  throw std::invalid_argument("--host " + name + ": not a host of " + rig.file + " (expected " +
                              joined(names) + ")");
}

std::vector<std::string> rig_display_args(const RigDisplay& d) {
  std::vector<std::string> args;
  if (d.fullscreen) args.push_back("--fullscreen");
  if (d.monitor) args.insert(args.end(), {"--monitor", std::to_string(*d.monitor)});
  if (d.panel_monitor)
    args.insert(args.end(), {"--panel-monitor", std::to_string(*d.panel_monitor)});
  if (d.panel_position)
    args.insert(args.end(), {"--panel-position", fmt::format("{},{}", d.panel_position->first,
                                                             d.panel_position->second)});
  if (d.msaa) args.insert(args.end(), {"--msaa", std::to_string(*d.msaa)});
  return args;
}

}  // namespace forearm::lab
