#pragma once
// The one exception type of btftile. Library code throws btf::Error with a
// message a user can act on: it names the file (or option) and the problem,
// e.g. "file X: view (30°,60°) has 80 lights, expected 81".
#include <fmt/format.h>

#include <stdexcept>
#include <string>

namespace btf {

class Error : public std::runtime_error {
public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

template <typename... Args>
[[noreturn]] void fail(fmt::format_string<Args...> format, Args&&... args) {
  throw Error(fmt::format(format, std::forward<Args>(args)...));
}

}  // namespace btf

// Invariants: a failed CHECK is a bug in btftile, not bad input.
#define BTF_CHECK(cond)                                                                     \
  do {                                                                                      \
    if (!(cond)) ::btf::fail("internal error: check failed: {} ({}:{})", #cond, __FILE__, __LINE__); \
  } while (0)

#ifdef NDEBUG
#define BTF_DCHECK(cond) \
  do {                   \
  } while (0)
#else
#define BTF_DCHECK(cond) BTF_CHECK(cond)
#endif
