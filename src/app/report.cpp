// How every subcommand turns what its body throws into an exit status and a message.
#include <iostream>

#include "commands.hpp"
#include "mode13/files.hpp"
#include "mode13/present.hpp"

namespace mode13::app {

int run_reporting(const std::string& command, const std::function<int()>& body) {
  try {
    return body();
  } catch (const LoadError& e) {  // the message names file:line
    std::cerr << "mode13: " << e.what() << '\n';
  } catch (const IoError& e) {
    std::cerr << "mode13: " << e.what() << '\n';
  } catch (const GlError& e) {
    std::cerr << "mode13 " << command << ": " << e.what() << '\n';
  } catch (const std::invalid_argument& e) {  // options that cannot be used together
    std::cerr << "mode13 " << command << ": " << e.what() << '\n';
    return kExitUsage;
  }
  return kExitBadInput;
}

}  // namespace mode13::app
