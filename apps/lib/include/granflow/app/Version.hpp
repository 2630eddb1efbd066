#pragma once
namespace granflow::app {
/// `git describe --always --dirty` of the build (stamped at every build).
const char* codeVersion();
}  // namespace granflow::app
