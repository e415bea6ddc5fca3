#pragma once
// What vipro wrote into an output folder, so that a later command removes exactly that and
// nothing of the user's. Every run writes `.vipro-manifest` into its folder: one line per entry
// it wrote, `f PATH` for a regular file, `d PATH` for a folder, PATH relative to the folder, in
// byte order. A rerun replaces the folder only when every entry in it is listed there, as the
// same kind (a file the user wrote into frames/, a folder named metrics.json, a `.x.tmp` of their
// own: each is refused, by name); it then removes the listed entries and nothing else.

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "vipro/io/files.hpp"

namespace vipro::io {

inline constexpr std::string_view manifest_name = ".vipro-manifest";

// lists everything now in `dir` (recursively, links not followed) into dir/.vipro-manifest
void write_manifest(const std::filesystem::path& dir);

// why vipro may not replace `dir`: the first entry (in byte order) it cannot prove it wrote, or
// the manifest's own fault; nullopt when every entry is listed as its kind, or dir is empty or absent
std::optional<std::string> unproven_entry(const std::filesystem::path& dir);

// removes the entries dir's manifest lists (those still of the listed kind), the manifest, and
// dir itself once empty; false when something else is left in it (dir then stays)
bool remove_listed(const std::filesystem::path& dir);

// adds regular files (names relative to dir) to dir's manifest, if it has one: a command that
// writes into a run's folder (plot's figures) so that the next run may replace them
void add_to_manifest(const std::filesystem::path& dir, std::span<const std::string> files);

// Files a command adds to a folder that may be a run's (plot's figures, analyze's map): made
// sure, before any is written, that each is absent or a regular file; when the folder is a run's
// (it has a manifest) its lock is held, so no run swaps it meanwhile, and done() lists the files
// in its manifest, so that the next run may replace them.
class FolderAdditions {
 public:
  FolderAdditions(std::filesystem::path dir, std::vector<std::string> names);
  void done();  // after the files are written

 private:
  std::filesystem::path dir_;
  std::vector<std::string> names_;
  std::optional<OutputLock> lock_;
};

}  // namespace vipro::io
