#include "vipro/io/manifest.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <vector>

#include "vipro/io/files.hpp"

namespace vipro::io {

namespace fs = std::filesystem;

namespace {

constexpr std::string_view header = "# vipro manifest 1: what vipro wrote in this folder; a rerun removes these entries, nothing else\n";
constexpr std::uintmax_t max_manifest_bytes = std::uintmax_t{64} << 20;

enum class Kind : char { file = 'f', folder = 'd', other = '?' };

Kind kind_of(const fs::file_status& s) {
  if (fs::is_regular_file(s)) return Kind::file;
  if (fs::is_directory(s)) return Kind::folder;
  return Kind::other;  // a link, a FIFO, a device, a socket: never something vipro wrote
}

const char* kind_name(Kind k) { return k == Kind::file ? "a file" : k == Kind::folder ? "a folder" : "neither a file nor a folder"; }

// a path a manifest may hold: relative, inside the folder (no "..", ".", empty or absolute parts)
bool inside(const std::string& path) {
  if (path.empty() || path.front() == '/' || path.back() == '/') return false;
  for (std::size_t at = 0; at <= path.size();) {
    const std::size_t end = std::min(path.find('/', at), path.size());
    const std::string_view part(path.data() + at, end - at);
    if (part.empty() || part == "." || part == "..") return false;
    at = end + 1;
  }
  return true;
}

struct Manifest {
  std::map<std::string, Kind> entries;
  std::string fault;  // why it is not one vipro wrote ("" when it is)
  bool present = false;
};

Manifest read_manifest(const fs::path& dir) {
  Manifest m;
  const fs::path file = dir / manifest_name;
  std::error_code ec;
  const auto status = fs::symlink_status(file, ec);
  if (!fs::exists(status)) return m;
  m.present = true;
  if (!fs::is_regular_file(status) || fs::file_size(file, ec) > max_manifest_bytes) {
    m.fault = "its " + std::string(manifest_name) + " is not a file vipro wrote";
    return m;
  }
  std::ifstream in(file, std::ios::binary);
  std::string line;
  for (std::int64_t number = 1; std::getline(in, line); ++number) {
    if (line.starts_with('#')) continue;
    const bool kind_ok = line.size() > 2 && (line[0] == 'f' || line[0] == 'd') && line[1] == ' ';
    if (!kind_ok || !inside(line.substr(2))) {
      m.fault = "its " + std::string(manifest_name) + " is not one vipro wrote (line " + std::to_string(number) + ")";
      return m;
    }
    m.entries[line.substr(2)] = static_cast<Kind>(line[0]);
  }
  if (in.bad()) m.fault = "its " + std::string(manifest_name) + " cannot be read";
  return m;
}

std::string relative_name(const fs::path& entry, const fs::path& dir) { return entry.lexically_relative(dir).generic_string(); }

}  // namespace

void write_manifest(const fs::path& dir) {
  std::vector<std::pair<std::string, Kind>> found;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    const std::string rel = relative_name(it->path(), dir);
    const Kind k = kind_of(it->symlink_status(ec));
    if (rel == manifest_name || k == Kind::other) continue;
    if (rel.find('\n') != std::string::npos) throw OutputError(it->path().string() + ": a name with a line break");
    found.emplace_back(rel, k);
  }
  if (ec) throw OutputError(dir.string() + ": cannot list what the run wrote: " + ec.message());
  std::sort(found.begin(), found.end());
  std::string text(header);
  for (const auto& [rel, k] : found) text.append(1, static_cast<char>(k)).append(" ").append(rel).append("\n");
  AtomicFile out(dir / manifest_name);
  out.write(text);
  out.commit();
}

std::optional<std::string> unproven_entry(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(fs::symlink_status(dir, ec))) return std::nullopt;
  const Manifest m = read_manifest(dir);
  if (!m.fault.empty()) return m.fault;
  std::optional<std::string> first;  // the first in byte order, whatever order the folder lists them
  std::string why;
  auto note = [&](const std::string& rel, std::string reason) {
    if (!first || rel < *first) first = rel, why = std::move(reason);
  };
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    const std::string rel = relative_name(it->path(), dir);
    if (rel == manifest_name) continue;
    const Kind k = kind_of(it->symlink_status(ec));
    const auto listed = m.entries.find(rel);
    if (listed == m.entries.end()) {
      note(rel, "holds '" + rel + "', which vipro did not write" +
                    (m.present ? std::string() : " (the folder has no " + std::string(manifest_name) + ")"));
    } else if (listed->second != k) {
      note(rel, "holds '" + rel + "' as " + kind_name(k) + ", where vipro wrote " + kind_name(listed->second));
    } else if (k == Kind::folder && (it->symlink_status(ec).permissions() & fs::perms::owner_write) == fs::perms::none) {
      // its entries could not be removed (or, as root, would be despite it): the bit is the user's word
      note(rel, "holds '" + rel + "' read-only, so vipro does not replace it (make it writable)");
    } else {
      continue;
    }
    if (k == Kind::folder) it.disable_recursion_pending();  // the folder itself is what is in the way
  }
  if (ec) return "cannot be read (" + ec.message() + ")";
  if (first) return why;
  return std::nullopt;
}

bool remove_listed(const fs::path& dir) {
  const Manifest m = read_manifest(dir);
  if (m.fault.empty()) {
    for (auto at = m.entries.rbegin(); at != m.entries.rend(); ++at) {  // a folder's entries before it
      const fs::path p = dir / at->first;
      struct stat st;
      if (::lstat(p.c_str(), &st) != 0) continue;
      if (at->second == Kind::file && S_ISREG(st.st_mode)) ::unlink(p.c_str());
      if (at->second == Kind::folder && S_ISDIR(st.st_mode)) ::rmdir(p.c_str());  // only once empty
    }
    // the manifest goes last, and only when nothing else is left: a folder that keeps something
    // else keeps its manifest too, so that no later cleanup takes that something for vipro's
    std::error_code ec;
    std::size_t left = 0;
    bool manifest_left = false;
    for (const auto& e : fs::directory_iterator(dir, ec)) ++left, manifest_left |= e.path().filename() == manifest_name;
    const bool only_manifest = !ec && left == 1 && manifest_left;
    struct stat st;
    const fs::path file = dir / manifest_name;
    if (only_manifest && ::lstat(file.c_str(), &st) == 0 && S_ISREG(st.st_mode)) ::unlink(file.c_str());
  }
  return ::rmdir(dir.c_str()) == 0;
}

void add_to_manifest(const fs::path& dir, std::span<const std::string> files) {
  Manifest m = read_manifest(dir);
  if (!m.present || !m.fault.empty()) return;
  for (const std::string& f : files)
    if (inside(f)) m.entries.emplace(f, Kind::file);
  std::string text(header);
  for (const auto& [rel, k] : m.entries) text.append(1, static_cast<char>(k)).append(" ").append(rel).append("\n");
  AtomicFile out(dir / manifest_name);
  out.write(text);
  out.commit();
}

FolderAdditions::FolderAdditions(fs::path dir, std::vector<std::string> names)
    : dir_(std::move(dir)), names_(std::move(names)) {
  ensure_directory(dir_);
  for (const std::string& n : names_) refuse_unless_regular(dir_ / n);
  std::error_code ec;
  if (fs::exists(fs::symlink_status(dir_ / manifest_name, ec))) {
    const fs::path target = fs::absolute(dir_).lexically_normal();
    lock_.emplace(target.filename().empty() ? target.parent_path() : target, "into this folder", "the output folder");
  }
}

void FolderAdditions::done() { add_to_manifest(dir_, names_); }

}  // namespace vipro::io
