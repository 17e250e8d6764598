#include "plugin/loader.hpp"

#include "plugin/abi1.hpp"
#include "plugin/device_check.hpp"
#include "plugin/names.hpp"
#include "plugin/schema.hpp"
#include "plugin/text.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

#include "core/regular_file.hpp"

namespace vfix::plugin {
namespace {

std::string_view elf_type_name(unsigned type) {
  switch (type) {
    case 1: return "a relocatable object";
    case 2: return "an executable";
    case 4: return "a core dump";
    default: return "of an unknown type";
  }
}

std::string join(const std::vector<std::string>& parts, std::string_view sep) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i > 0) out += sep;
    out += parts[i];
  }
  return out;
}

}  // namespace

struct LibraryAccess {
  static void set_entry(Library& l, const vfix_entry* e) { l.entry_ = e; }
  static void set_legacy(Library& l, std::unique_ptr<abi1::Adapter> a) { l.legacy_ = std::move(a); }
};

Library::Library(void* handle, std::filesystem::path file)
    : handle_(handle), file_(std::move(file)) {}

std::shared_ptr<Library> Library::open(const std::filesystem::path& file, std::string* reason) {
  // dlopen searches the library path for a name without a slash; a plugin is
  // always the file it names.
  std::error_code ec;
  std::filesystem::path absolute = std::filesystem::absolute(file, ec);
  if (ec) absolute = file;
  dlerror();
  void* handle = dlopen(absolute.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* e = dlerror();
    std::string_view why = e != nullptr ? e : "unknown dlopen error";
    // glibc prefixes the file itself; the refusal line names it already.
    const std::string prefix = cat(absolute.native(), ": ");
    if (why.starts_with(prefix)) why.remove_prefix(prefix.size());
    if (reason != nullptr) *reason = cat("cannot load: ", why);
    return nullptr;
  }
  return std::shared_ptr<Library>(new Library(handle, file));
}

Library::~Library() {
  // CLAP's rule: no call into the library after deinit, and deinit only
  // after an init that succeeded.
  if (entry_ != nullptr && entry_->deinit != nullptr) entry_->deinit();
  legacy_.reset();
  dlclose(handle_);
}

void* Library::symbol(const char* name) const {
  dlerror();
  return dlsym(handle_, name);
}

std::optional<std::string> check_shared_library_file(const std::filesystem::path& file) {
  // A FIFO, socket or device is refused before it is opened (a FIFO would
  // block the open, here and in dlopen): core/regular_file.hpp.
  FileError fe;
  const FileDescriptor fd = open_regular_file(file, &fe);
  if (!fd) {
    if (fe.code != 0) return cat("cannot read: ", std::strerror(fe.code));
    return cat("not a shared library (it ", fe.message, ")");
  }
  // e_ident (16 bytes) then e_type (2 bytes, in the file's byte order).
  std::array<unsigned char, 18> head{};
  std::size_t got = 0;
  while (got < head.size()) {
    const ssize_t n = ::read(fd.get(), head.data() + got, head.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return cat("cannot read: ", std::strerror(errno));
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  if (got < 4 || head[0] != 0x7f || head[1] != 'E' || head[2] != 'L' || head[3] != 'F')
    return std::string("not a shared library (no ELF header)");
  if (got < head.size()) return std::string("not a shared library (truncated ELF header)");
  const bool little = head[5] == 1;
  const unsigned type = little ? head[16] | (head[17] << 8) : head[17] | (head[16] << 8);
  constexpr unsigned kSharedObject = 3;  // ET_DYN
  if (type != kSharedObject)
    return cat("not a shared library (the ELF file is ", elf_type_name(type), ")");
  return std::nullopt;
}

std::string version_text(const vfix_version& v) {
  return cat(std::to_string(v.major), ".", std::to_string(v.minor), ".", std::to_string(v.revision));
}

namespace {

constexpr const char* kRebuild =
    "rebuild the plugin against this vfix's <vfix/sdk.hpp> (an SDK plugin needs no source "
    "change)";

template <class Fn>
Fn as_function(void* sym) {
  Fn fn = nullptr;
  static_assert(sizeof fn == sizeof sym);
  std::memcpy(&fn, &sym, sizeof fn);  // POSIX: a dlsym result may be a function
  return fn;
}

// The factory's functions, as the loader needs them; empty when usable.
std::vector<std::string> check_factory(const vfix_plugin_factory& f) {
  std::vector<std::string> p;
  if (f.struct_size < sizeof(vfix_plugin_factory))
    p.push_back(cat("factory struct_size ", std::to_string(f.struct_size), " is smaller than ",
                    VFIX_PLUGIN_FACTORY_ID, "'s ", std::to_string(sizeof(vfix_plugin_factory))));
  else {
    if (f.get_plugin_count == nullptr) p.push_back("factory: get_plugin_count is null");
    if (f.get_plugin_descriptor == nullptr) p.push_back("factory: get_plugin_descriptor is null");
    if (f.create_plugin == nullptr) p.push_back("factory: create_plugin is null");
    if (f.destroy_plugin == nullptr) p.push_back("factory: destroy_plugin is null");
    if (f.get_interface == nullptr) p.push_back("factory: get_interface is null");
  }
  return p;
}

// An ABI 1 library: its one descriptor behind the adapter.
std::optional<std::string> open_abi1(Library& lib, void* sym, LoadedLibrary& out,
                                     const vfix_plugin_factory** factory) {
  const abi1::Descriptor* old = as_function<abi1::EntryFn>(sym)();
  if (old == nullptr) return cat(VFIX_ENTRY_SYMBOL_ABI1, " returned NULL");
  if (std::optional<std::string> why = abi1::check(*old)) return why;
  std::vector<std::string> p;
  if (old->create == nullptr) p.push_back("create is null");
  if (old->destroy == nullptr) p.push_back("destroy is null");
  if (old->get_interface == nullptr) p.push_back("get_interface is null");
  if (!p.empty()) return join(p, "; ");
  auto adapter = std::make_unique<abi1::Adapter>(old);
  *factory = adapter->factory();
  LibraryAccess::set_legacy(lib, std::move(adapter));
  out.abi = vfix_version{1, 0, 0};  // ABI 1 never said its minor
  return std::nullopt;
}

}  // namespace

std::optional<LoadedLibrary> load_library(const std::filesystem::path& file,
                                          std::string* reason) {
  auto refuse = [&](std::string why) -> std::optional<LoadedLibrary> {
    if (reason != nullptr) *reason = std::move(why);
    return std::nullopt;
  };
  if (std::optional<std::string> bad = check_shared_library_file(file)) return refuse(*bad);

  std::string why;
  std::shared_ptr<Library> lib = Library::open(file, &why);
  if (!lib) return refuse(why);

  LoadedLibrary out;
  const vfix_plugin_factory* factory = nullptr;
  if (void* sym = lib->symbol(VFIX_ENTRY_SYMBOL)) {
    const vfix_entry* entry = as_function<vfix_get_entry_fn>(sym)();
    if (entry == nullptr) return refuse(cat(VFIX_ENTRY_SYMBOL, " returned NULL"));
    // The version first, and nothing else of a major version we do not speak.
    if (entry->abi.major != VFIX_ABI_VERSION_MAJOR)
      return refuse(cat("built against ABI ", version_text(entry->abi), "; this vfix speaks ABI ",
                        std::to_string(VFIX_ABI_VERSION_MAJOR), ".",
                        std::to_string(VFIX_ABI_VERSION_MINOR), " (and adapts ABI 1.x): ",
                        kRebuild));
    out.abi = entry->abi;
    for (auto [missing, field] : {std::pair{entry->init == nullptr, "init"},
                                  {entry->deinit == nullptr, "deinit"},
                                  {entry->get_factory == nullptr, "get_factory"}})
      if (missing) return refuse(cat("entry: ", field, " is null"));
    const std::string path = std::filesystem::absolute(file).string();
    if (!entry->init(path.c_str())) return refuse(cat("init(\"", path, "\") refused to load"));
    LibraryAccess::set_entry(*lib, entry);  // deinit from here on
    factory = static_cast<const vfix_plugin_factory*>(entry->get_factory(VFIX_PLUGIN_FACTORY_ID));
    if (factory == nullptr)
      return refuse(cat("get_factory(\"", VFIX_PLUGIN_FACTORY_ID, "\") returned NULL"));
    const std::vector<std::string> problems = check_factory(*factory);
    if (!problems.empty()) return refuse(join(problems, "; "));
  } else if (void* old = lib->symbol(VFIX_ENTRY_SYMBOL_ABI1)) {
    if (std::optional<std::string> bad = open_abi1(*lib, old, out, &factory)) return refuse(*bad);
  } else {
    return refuse(cat("no entry point '", VFIX_ENTRY_SYMBOL, "' (nor ABI 1's '",
                      VFIX_ENTRY_SYMBOL_ABI1, "')"));
  }

  const uint32_t count = factory->get_plugin_count(factory);
  if (count == 0) return refuse("the factory offers no plugin");
  for (uint32_t i = 0; i < count; ++i) {
    const vfix_plugin_descriptor* desc = factory->get_plugin_descriptor(factory, i);
    const std::string who =
        count == 1 ? std::string()
                   : cat("plugin #", std::to_string(i),
                         desc != nullptr && desc->struct_size >= sizeof(vfix_plugin_descriptor) &&
                                 desc->name != nullptr
                             ? cat(" '", desc->name, "'")
                             : std::string(),
                         ": ");
    if (desc == nullptr) {
      out.refused.push_back(
          cat(who, "get_plugin_descriptor(", std::to_string(i), ") returned NULL"));
      continue;
    }
    const void* api = nullptr;
    if (desc->struct_size >= sizeof(vfix_plugin_descriptor)) {
      const std::string id(interface_id(desc->kind, out.abi.major));
      if (!id.empty()) api = factory->get_interface(factory, i, id.c_str());
    }
    std::vector<std::string> problems = validate_descriptor(*desc, api, out.abi.major);
    // The optional scene check of a device: a table it hands out must be
    // usable, since the compiler calls it for every scene.
    if (problems.empty())
      if (std::optional<std::string> bad = device_check_problem(
              query_device_check(*factory, i, desc->kind, out.abi.major)))
        problems.push_back(std::move(*bad));
    if (!problems.empty()) {
      out.refused.push_back(cat(who, join(problems, "; ")));
      continue;
    }
    out.plugins.push_back(LoadedPlugin{desc, factory, i, api});
  }
  if (out.plugins.empty()) {
    // One plugin: its reason alone, as before factories.
    if (out.refused.size() == 1) return refuse(out.refused.front());
    return refuse(join(out.refused, "; "));
  }
  out.library = std::move(lib);
  return out;
}

}  // namespace vfix::plugin
