// OutputFolder (files.hpp): a run's folder as one transaction, removing only what vipro wrote.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

#include "vipro/io/files.hpp"
#include "vipro/io/manifest.hpp"
#include "process_umask.hpp"

namespace vipro::io {

namespace fs = std::filesystem;

namespace {

std::string hidden_beside(const fs::path& target, const char* suffix) {
  std::string name(1, '.');
  name.append(target.filename().string()).append(suffix);
  return (target.parent_path() / name).string();
}

bool temp_name(const std::string& n) { return n.starts_with(".") && n.ends_with(".tmp"); }

// a killed run's staging folder holds only outputs being written: the run's names (a folder of
// them holding files only, as frames/ does) and temporary files
bool only_outputs(const fs::path& staging, std::span<const std::string_view> names) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(staging, ec)) {
    const std::string n = e.path().filename().string();
    const auto s = e.symlink_status(ec);
    if (temp_name(n) && fs::is_regular_file(s)) continue;
    if (std::find(names.begin(), names.end(), n) == names.end()) return false;
    if (fs::is_directory(s)) {
      for (const auto& inner : fs::directory_iterator(e.path(), ec))
        if (!fs::is_regular_file(inner.symlink_status(ec))) return false;
    } else if (!fs::is_regular_file(s)) {
      return false;
    }
  }
  return !ec;
}

// staging folders of earlier runs into this target that were killed before they could clean up:
// removed when they hold only what a run writes (a manifest's entries, or outputs being written)
void remove_stale_staging(const fs::path& target, std::span<const std::string_view> names) {
  const std::string prefix = "." + target.filename().string() + ".";
  std::error_code ec;
  std::vector<fs::path> stale;
  for (const auto& e : fs::directory_iterator(target.parent_path(), ec)) {
    const std::string n = e.path().filename().string();
    const bool staging = n.size() == prefix.size() + 6 + 8 && n.ends_with(".staging");
    const bool aside = n.size() == prefix.size() + 6 + 12 && n.ends_with(".staging.old");  // no RENAME_EXCHANGE
    if (n.rfind(prefix, 0) == 0 && (staging || aside) && fs::is_directory(e.symlink_status(ec)))
      stale.push_back(e.path());
  }
  for (const fs::path& p : stale) {
    if (fs::exists(fs::symlink_status(p / manifest_name, ec))) {
      if (!unproven_entry(p)) remove_listed(p);
    } else if (only_outputs(p, names)) {
      fs::remove_all(p, ec);
    }
  }
}

bool exists_at(const fs::path& p) {
  std::error_code ec;
  return fs::exists(fs::symlink_status(p, ec));
}

}  // namespace

std::optional<std::string> folder_in_the_way(const fs::path& dir) {
  struct stat st;
  if (::lstat(dir.c_str(), &st) != 0) return std::nullopt;
  if (S_ISLNK(st.st_mode)) return "is a symbolic link; give the folder itself as --out";
  if (!S_ISDIR(st.st_mode)) return "exists and is not a folder";
  if ((st.st_mode & S_IWUSR) == 0) return "is read-only; vipro does not replace it (make it writable or give another --out)";
  if (auto why = unproven_entry(dir)) return *why + "; give another --out or move it away (a run replaces the whole folder)";
  return std::nullopt;
}

OutputFolder::OutputFolder(fs::path target, std::span<const std::string_view> names) {
  target_ = fs::absolute(std::move(target)).lexically_normal();
  if (target_.filename().empty()) target_ = target_.parent_path();  // a trailing slash
  const std::string shown = target_.string();
  if (target_ == target_.root_path() || target_.filename().empty())
    throw OutputRefused(shown + ": cannot be the output folder (give a folder of its own)");
  if (const auto why = folder_in_the_way(target_)) throw OutputRefused(shown + ": " + *why);
  const fs::path parent = target_.parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw OutputError(shown + ": cannot create the output folder: " + ec.message());
  lock_.emplace(target_, "into this folder", "the output folder");
  if (const auto why = folder_in_the_way(target_)) throw OutputRefused(shown + ": " + *why);  // as it is under the lock
  remove_stale_staging(target_, names);
  // mkdtemp needs the X's last: make the folder exclusively, then give it the suffix
  std::string base = hidden_beside(target_, ".XXXXXX");
  std::vector<char> made(base.begin(), base.end());
  made.push_back('\0');
  if (!::mkdtemp(made.data())) {
    const int e = errno;
    throw OutputError(shown + ": cannot create the output folder: " + std::strerror(e));
  }
  ::chmod(made.data(), 0777 & ~detail::process_umask);  // what mkdir would have given
  staging_ = fs::path(std::string(made.data()) + ".staging");
  if (::rename(made.data(), staging_.c_str()) != 0) {
    const int e = errno;
    ::rmdir(made.data());
    staging_.clear();
    throw OutputError(shown + ": cannot create the output folder: " + std::strerror(e));
  }
}

OutputFolder::~OutputFolder() {
  std::error_code ec;
  if (!committed_ && !staging_.empty()) fs::remove_all(staging_, ec);  // made by mkdtemp: all of it is this run's
}

void OutputFolder::swap_into(const fs::path& place) {
  const std::string shown = place.string();
  if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, place.c_str(), RENAME_NOREPLACE) == 0) return;
  if (errno != EEXIST && errno != EINVAL) {
    const int e = errno;
    throw OutputError(shown + ": cannot move the outputs into place: " + std::strerror(e));
  }
  if (exists_at(place)) {  // what the earlier run left, checked again: a file may have come in during the run
    if (const auto why = folder_in_the_way(place)) throw OutputRefused(shown + ": " + *why);
  }
  fs::path earlier = staging_;  // after the exchange the staging name holds the earlier outputs
  if (!exists_at(place)) {      // RENAME_NOREPLACE unknown to this file system, and nothing there
    if (::rename(staging_.c_str(), place.c_str()) != 0) {
      const int e = errno;
      throw OutputError(shown + ": cannot move the outputs into place: " + std::strerror(e));
    }
    return;
  }
  if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, place.c_str(), RENAME_EXCHANGE) != 0) {
    // no atomic exchange on this file system: the earlier folder aside, then the new one in
    earlier = staging_.string() + ".old";
    if (::rename(place.c_str(), earlier.c_str()) != 0) {
      const int e = errno;
      throw OutputError(shown + ": cannot move the earlier outputs aside: " + std::strerror(e));
    }
    if (::rename(staging_.c_str(), place.c_str()) != 0) {
      const int e = errno;
      ::rename(earlier.c_str(), place.c_str());
      throw OutputError(shown + ": cannot move the outputs into place: " + std::strerror(e));
    }
  }
  committed_ = true;
  if (!remove_listed(earlier))  // something came in between the check and the exchange: it stays
    std::fprintf(stderr, "warning: %s: what was written into it during the run is in %s\n", shown.c_str(),
                 earlier.c_str());
}

void OutputFolder::commit() {
  write_manifest(staging_);
  swap_into(target_);
  committed_ = true;
}

fs::path OutputFolder::keep_incomplete() {
  write_manifest(staging_);
  fs::path kept = target_;
  kept += ".incomplete";
  // an older TARGET.incomplete vipro cannot prove it wrote stays; this run's go beside it
  for (int n = 2; folder_in_the_way(kept) && n < 1000; ++n) kept = target_.string() + ".incomplete-" + std::to_string(n);
  swap_into(kept);
  committed_ = true;
  return kept;
}

}  // namespace vipro::io
