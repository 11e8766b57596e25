#pragma once
// Error types. Each carries what a user needs to find the problem.
#include <stdexcept>
#include <string>

namespace boomsph {

/// Bad input: a case file that does not parse or is inconsistent. Exit status 2.
class CaseError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// A run that went unstable (NaN, particle out of the domain, density blow-up, dt collapse).
/// Exit status 3.
class InstabilityError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// Anything wrong with files on disk (missing snapshot, unwritable folder). Exit status 4.
class IoError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

}  // namespace boomsph
