#include "plugin/registry.hpp"

#include "plugin/names.hpp"
#include "plugin/suggest.hpp"
#include "plugin/text.hpp"

#include <algorithm>

namespace vfix::plugin {

std::string Refusal::line() const { return cat(file, ": ", reason); }

void Registry::refuse(const std::filesystem::path& file, std::string reason) {
  refusals_.push_back(Refusal{file.string(), std::move(reason)});
}

void Registry::scan_directory(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::directory_iterator it(dir, ec);
  if (ec) {
    refuse(dir, cat("cannot read the plugin directory: ", ec.message()));
    return;
  }
  std::vector<std::filesystem::path> files;
  for (const std::filesystem::directory_entry& e : it) {
    if (e.path().extension() != ".so") continue;
    // A dangling link is kept, to be refused as unreadable: a stale install
    // should be visible. FIFOs and the like are skipped (opening one blocks).
    std::error_code ec_regular, ec_link, ec_exists;
    const bool regular = e.is_regular_file(ec_regular);
    const bool dangling = e.is_symlink(ec_link) && !e.exists(ec_exists);
    if (regular || dangling) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (const std::filesystem::path& f : files) load_file(f);
}

bool Registry::load_file(const std::filesystem::path& file) {
  std::string reason;
  std::optional<LoadedLibrary> loaded = load_library(file, &reason);
  if (!loaded) {
    refuse(file, std::move(reason));
    return false;
  }
  bool all = loaded->refused.empty();
  for (std::string& why : loaded->refused) refuse(file, std::move(why));
  for (const LoadedPlugin& p : loaded->plugins) {
    const auto kind = static_cast<vfix_kind>(p.desc->kind);
    if (const PluginEntry* other = find(kind, p.desc->name)) {
      // Same kind and name twice is a hard error, as in MuJoCo: which one a
      // script would get must not depend on the search path order silently.
      if (other->file == file && other->library == loaded->library)
        refuse(file, cat("duplicate ", kind_name(kind), " '", p.desc->name,
                         "': the library declares it twice (plugins #",
                         std::to_string(other->index), " and #", std::to_string(p.index), ")"));
      else
        refuse(file, cat("duplicate ", kind_name(kind), " '", p.desc->name,
                         "': already loaded from ", other->file.string()));
      all = false;
      continue;
    }
    entries_.push_back(std::make_unique<PluginEntry>(PluginEntry{
        file, p.desc, kind, p.api, p.factory, p.index, loaded->abi, loaded->library}));
  }
  return all;
}

const PluginEntry* Registry::find(vfix_kind kind, std::string_view name) const {
  for (const auto& e : entries_)
    if (e->kind == kind && name == e->desc->name) return e.get();
  return nullptr;
}

std::vector<const PluginEntry*> Registry::entries() const {
  std::vector<const PluginEntry*> out;
  out.reserve(entries_.size());
  for (const auto& e : entries_) out.push_back(e.get());
  std::sort(out.begin(), out.end(), [](const PluginEntry* a, const PluginEntry* b) {
    if (a->kind != b->kind) return a->kind < b->kind;
    return std::string_view(a->desc->name) < std::string_view(b->desc->name);
  });
  return out;
}

std::vector<std::string> Registry::suggest(vfix_kind kind, std::string_view name) const {
  std::vector<std::string_view> names;
  for (const auto& e : entries_)
    if (e->kind == kind) names.emplace_back(e->desc->name);
  return suggest_names(name, names);
}

}  // namespace vfix::plugin
