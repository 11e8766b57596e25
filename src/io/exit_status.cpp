#include "io/exit_status.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <new>

#include "core/archive.hpp"
#include "core/errors.hpp"

namespace boomsph {

int guarded(const std::function<int()>& f) {
  try {
    return f();
  } catch (const CaseError& e) {
    fmt::print(stderr, "boomsph: error: {}\n", e.what());
    return kExitBadInput;
  } catch (const InstabilityError& e) {
    fmt::print(stderr, "boomsph: the run went unstable: {}\n  The last good snapshot and checkpoint are kept.\n", e.what());
    return kExitUnstable;
  } catch (const IoError& e) {
    fmt::print(stderr, "boomsph: file error: {}\n", e.what());
    return kExitFile;
  } catch (const std::filesystem::filesystem_error& e) {
    fmt::print(stderr, "boomsph: file error: {}\n", e.what());
    return kExitFile;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr, "boomsph: out of memory; raise resolution.dx\n");
    return kExitFile;
  } catch (const std::exception& e) {
    fmt::print(stderr, "boomsph: internal error: {}\n", e.what());
    return kExitInternal;
  }
}

}  // namespace boomsph
