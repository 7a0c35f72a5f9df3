#pragma once
// Error tiers (docs/ARCHITECTURE.md): bad user input throws a UserError whose message names the
// file, the key path, the value and what is allowed; the `quadloop` program prints it and exits 2.
#include <stdexcept>
#include <string>

namespace quadloop::sim {

/// Bad input from a user: config, map, world or command line. Exit status 2.
class UserError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A config file or --set override is malformed or out of range.
class ConfigError : public UserError {
 public:
  using UserError::UserError;
};

/// An MJCF model or world failed to load or compose.
class WorldError : public UserError {
 public:
  using UserError::UserError;
};

}  // namespace quadloop::sim
