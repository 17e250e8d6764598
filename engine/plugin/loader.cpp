#include "plugin/loader.hpp"

#include "plugin/names.hpp"
#include "plugin/schema.hpp"
#include "plugin/text.hpp"

#include <dlfcn.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>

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

std::shared_ptr<const Library> Library::open(const std::filesystem::path& file,
                                             std::string* reason) {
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
  return std::shared_ptr<const Library>(new Library(handle, file));
}

Library::~Library() { dlclose(handle_); }

void* Library::symbol(const char* name) const {
  dlerror();
  return dlsym(handle_, name);
}

std::optional<std::string> check_shared_library_file(const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) return std::string("not a shared library (a directory)");
  std::ifstream in(file, std::ios::binary);
  if (!in) return cat("cannot read: ", std::strerror(errno));
  // e_ident (16 bytes) then e_type (2 bytes, in the file's byte order).
  std::array<unsigned char, 18> head{};
  in.read(reinterpret_cast<char*>(head.data()), head.size());
  const auto got = static_cast<std::size_t>(in.gcount());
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

std::optional<LoadedPlugin> load_plugin(const std::filesystem::path& file, std::string* reason) {
  auto refuse = [&](std::string why) -> std::optional<LoadedPlugin> {
    if (reason != nullptr) *reason = std::move(why);
    return std::nullopt;
  };
  if (std::optional<std::string> bad = check_shared_library_file(file)) return refuse(*bad);

  std::string why;
  std::shared_ptr<const Library> lib = Library::open(file, &why);
  if (!lib) return refuse(why);

  void* sym = lib->symbol(VFIX_ENTRY_SYMBOL);
  if (sym == nullptr) return refuse(cat("no entry point '", VFIX_ENTRY_SYMBOL, "'"));
  vfix_plugin_entry_fn entry = nullptr;
  static_assert(sizeof entry == sizeof sym);
  std::memcpy(&entry, &sym, sizeof entry);  // POSIX: a dlsym result may be a function

  const vfix_plugin_descriptor* desc = entry();
  if (desc == nullptr) return refuse(cat(VFIX_ENTRY_SYMBOL, " returned NULL"));
  const std::vector<std::string> problems = validate_descriptor(*desc);
  if (!problems.empty()) return refuse(join(problems, "; "));

  const std::string id(interface_id(desc->kind));
  return LoadedPlugin{std::move(lib), desc, desc->get_interface(id.c_str())};
}

}  // namespace vfix::plugin
