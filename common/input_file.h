// Input files read whole into memory before anything starts (scenarios, weight checkpoints, DDS
// profiles): only a regular file (after symlinks) of bounded size, so that a FIFO cannot hang a
// start and /dev/zero or a huge file cannot exhaust memory or time before the parser refuses it.
#pragma once

#include <cstddef>
#include <string>

namespace armloop {

// The whole text of `path`. Throws InputError "path: reason" when it cannot be opened, is not a
// regular file (a FIFO, a device, a directory, a socket) or holds more than `max_bytes`; `what`
// names the file's role in the message ("scenario file"). Never blocks on a FIFO: it is opened
// non-blocking and refused by its type before any read.
std::string read_input_file(const std::string& path, std::size_t max_bytes,
                            const std::string& what);

// The same checks without reading it (a file another library reads itself: a Fast DDS profile).
void check_input_file(const std::string& path, std::size_t max_bytes, const std::string& what);

// "1 MiB", "64 KiB", "512 bytes": a limit as the messages print it.
std::string byte_size_text(std::size_t bytes);

}  // namespace armloop
