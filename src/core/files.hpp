// Reading an input file (a case, a template, a catalogue) whole, with a limit on its size and, for
// what is not a regular file, on the time it may take, so that
// no input can make hstcad read without end: a 100 MB file, /dev/zero or a pipe that never
// closes is refused after at most `max_bytes` + 1 bytes, with the file named.
#pragma once

#include <cstdint>
#include <string>

namespace hstcad {

/// The bytes of `path`. `what` names the kind of file in messages ("case file"). Throws
/// input_error (file: rule) when the path does not exist, is a directory, cannot be opened, or
/// holds more than `max_bytes` bytes.
std::string read_input_file(const std::string& path, const std::string& what, std::uintmax_t max_bytes);

}  // namespace hstcad
