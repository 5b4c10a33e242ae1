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

/// Why read_regular_file gave no text.
enum class read_refusal {
  none,         ///< read whole
  cannot_open,  ///< missing, or the system refused (`error` says why)
  link,         ///< a symbolic link, and links were not to be followed
  not_regular,  ///< a FIFO, a device, a folder: never read, so never blocking
  too_large,    ///< more than the limit (`size` says how much)
  read_error,   ///< a read failed (`error` says why)
};

struct regular_file_text {
  std::string text;
  read_refusal refused = read_refusal::none;
  int error = 0;            ///< errno of cannot_open and read_error
  std::uintmax_t size = 0;  ///< the file's size [B]
};

/// The bytes of the regular file `name` relative to the folder `dirfd` (AT_FDCWD: a path), of at
/// most `max_bytes`, read without blocking. Without `follow`, a symbolic link is refused: what
/// hstcad reads back from its output tree (records, inputs.sha256, results.json) is read so,
/// where anyone with write access may have planted a link. Never throws for the file's sake;
/// the caller words the refusal for its file.
regular_file_text read_regular_file(int dirfd, const std::string& name, std::uintmax_t max_bytes,
                                    bool follow);

}  // namespace hstcad
