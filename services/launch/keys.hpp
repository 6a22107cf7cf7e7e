#pragma once
// Single keystrokes from the operator's terminal, without Enter and without echo, while the
// launcher keeps drawing its status line. Active only when stdin is a terminal; the terminal's
// settings are restored when this goes out of scope (Ctrl-C still works: ISIG stays on).
#include <termios.h>

namespace talus::launch {

class TerminalKeys {
 public:
  TerminalKeys();
  ~TerminalKeys();
  TerminalKeys(const TerminalKeys&) = delete;
  TerminalKeys& operator=(const TerminalKeys&) = delete;
  bool active() const { return active_; }
  // The next key pressed, or 0 when none is waiting. Never blocks.
  int poll();

 private:
  bool active_ = false;
  termios saved_{};
};

}  // namespace talus::launch
