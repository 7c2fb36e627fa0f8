#include "cli/exit_status.hpp"

#include "core/util/json_config.hpp"

namespace tpgx::cli {

Failure classify_failure(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const ConfigError& e) {
    return {kBadInput, e.what()};
  } catch (const std::exception& e) {
    return {kInternal, e.what()};
  } catch (...) {
    return {kInternal, "an exception of unknown type"};
  }
}

}  // namespace tpgx::cli
