#include "fingerprint.hpp"

#include <cstdint>
#include <cstdio>
#include <fstream>

#include "vipro/version.hpp"

namespace vipro::app::sweep {

namespace {

// FNV-1a over the scene's text: a change to any byte shows (not a defence against tampering)
std::string text_hash(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ull;
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace

Fingerprint Fingerprint::of(const std::string& scene_source, const std::string& scene_text,
                            const std::vector<std::string>& sets, const std::vector<std::string>& vary, bool physics) {
  Fingerprint f;
  f.lines.push_back(std::string("vipro ") + vipro::version);
  f.lines.push_back("scene " + scene_source + " " + text_hash(scene_text));
  for (const std::string& s : sets) f.lines.push_back("set " + s);
  for (const std::string& v : vary) f.lines.push_back("vary " + v);
  f.lines.push_back(physics ? "physics on" : "physics off");
  for (std::string& l : f.lines)  // one line each, whatever an argument holds
    for (char& c : l)
      if (c == '\n' || c == '\r') c = ' ';
  return f;
}

std::string Fingerprint::text() const {
  std::string t;
  for (const std::string& l : lines) t += l + "\n";
  return t;
}

std::optional<Fingerprint> Fingerprint::read(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  Fingerprint f;
  for (std::string line; std::getline(in, line);) f.lines.push_back(line);
  return f;
}

std::string Fingerprint::difference(const Fingerprint& earlier) const {
  auto missing_from = [](const Fingerprint& a, const Fingerprint& b) -> std::string {
    for (const std::string& l : a.lines) {
      bool found = false;
      for (const std::string& m : b.lines) found = found || m == l;
      if (!found) return l;
    }
    return "";
  };
  if (const std::string now = missing_from(*this, earlier); !now.empty()) {
    const std::string before = missing_from(earlier, *this);
    return "'" + now + "' now" + (before.empty() ? " was not there before" : ", '" + before + "' before");
  }
  if (const std::string before = missing_from(earlier, *this); !before.empty()) return "'" + before + "' is not there now";
  if (lines != earlier.lines) return "the order of --set or --vary";
  return "";
}

}  // namespace vipro::app::sweep
