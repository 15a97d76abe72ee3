/*=========================================================================
 *
 *  LinesOfCurvature: lines of curvature for polyp detection in CT colonography.
 *
 *  Licensed under the Apache License, Version 2.0 (the "License");
 *  you may not use this file except in compliance with the License.
 *  You may obtain a copy of the License at
 *
 *         http://www.apache.org/licenses/LICENSE-2.0.txt
 *
 *=========================================================================*/
// The X display VTK renders into (Debian's VTK 9.1 has neither OSMesa nor EGL): DISPLAY, or a private Xvfb.
// Xlib's macros (Status, None, Bool) stay inside this file.
#include "RenderPatch.h"

#include <vtkRenderWindow.h>
#include <vtkRendererCollection.h>
#include <vtkSmartPointer.h>

#include <X11/Xlib.h>
#include <csignal>
#include <cstdlib>
#include <fcntl.h>
#include <mutex>
#include <poll.h>
#include <stdexcept>
#include <string>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace polypcad {

namespace {
/** The private Xvfb of this process, stopped when the process ends. */
struct PrivateXServer
{
  pid_t Pid{ -1 };
  ~PrivateXServer()
  {
    if (Pid > 0)
    {
      kill(Pid, SIGTERM);
      for (int i = 0; i < 100 && waitpid(Pid, nullptr, WNOHANG) == 0; ++i)
      {
        usleep(20000);
      }
      if (waitpid(Pid, nullptr, WNOHANG) == 0)
      {
        kill(Pid, SIGKILL);
        waitpid(Pid, nullptr, 0);
      }
    }
  }
};

bool
CanOpenDisplay(const char * name)
{
  if (name == nullptr || *name == '\0')
  {
    return false;
  }
  Display * display = XOpenDisplay(name);
  if (display == nullptr)
  {
    return false;
  }
  XCloseDisplay(display);
  return true;
}

void
StartPrivateXServer(PrivateXServer & server)
{
  int fds[2];
  if (pipe(fds) != 0)
  {
    throw std::runtime_error("cannot render: no X display and no pipe to start Xvfb");
  }
  const std::string fd = std::to_string(fds[1]);
  const pid_t       pid = fork();
  if (pid < 0)
  {
    close(fds[0]);
    close(fds[1]);
    throw std::runtime_error("cannot render: no X display and Xvfb could not be started (fork failed)");
  }
  if (pid == 0)
  {
    // Child: quiet, dies with its parent.
    close(fds[0]);
    // The parent may block signals for a handler thread: the server must see SIGTERM.
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    signal(SIGTERM, SIG_DFL);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    const int devnull = open("/dev/null", O_RDWR);
    if (devnull >= 0)
    {
      dup2(devnull, 0);
      dup2(devnull, 1);
      dup2(devnull, 2);
    }
    execlp("Xvfb",
           "Xvfb",
           "-displayfd",
           fd.c_str(),
           "-nolisten",
           "tcp",
           "-noreset",
           "-screen",
           "0",
           "1920x1200x24",
           static_cast<char *>(nullptr));
    _exit(127);
  }
  close(fds[1]);
  server.Pid = pid;
  // Xvfb writes its display number and a newline once it accepts connections.
  std::string   number;
  struct pollfd wait = { fds[0], POLLIN, 0 };
  while (number.find('\n') == std::string::npos && poll(&wait, 1, 20000) > 0)
  {
    char      buffer[16];
    const int n = static_cast<int>(read(fds[0], buffer, sizeof(buffer)));
    if (n <= 0)
    {
      break;
    }
    number.append(buffer, static_cast<std::size_t>(n));
  }
  close(fds[0]);
  while (!number.empty() && (number.back() == '\n' || number.back() == ' '))
  {
    number.pop_back();
  }
  const std::string display = ":" + number;
  if (number.empty() || !CanOpenDisplay(display.c_str()))
  {
    kill(pid, SIGTERM);
    waitpid(pid, nullptr, 0);
    server.Pid = -1;
    throw std::runtime_error("cannot render: DISPLAY is unset or cannot be opened and Xvfb did not start "
                             "(install the xvfb package, or run under xvfb-run)");
  }
  setenv("DISPLAY", display.c_str(), 1);
}

} // namespace

void
EnsureRenderingDisplay()
{
  static std::mutex           mutex;
  static PrivateXServer       server;
  static bool                 ready = false;
  std::lock_guard<std::mutex> lock(mutex);
  if (ready)
  {
    return;
  }
  if (!CanOpenDisplay(std::getenv("DISPLAY")))
  {
    StartPrivateXServer(server);
  }
  ready = true;
}

vtkRenderWindow *
SharedOffscreenWindow(int width, int height)
{
  EnsureRenderingDisplay(); // first: the display outlives the window
  static vtkSmartPointer<vtkRenderWindow> window;
  if (window == nullptr)
  {
    window = vtkSmartPointer<vtkRenderWindow>::New();
    window->SetOffScreenRendering(1);
    window->SetMultiSamples(0);
  }
  window->GetRenderers()->RemoveAllItems();
  window->SetSize(width, height);
  return window;
}

} // namespace polypcad
