// stochspec_view_wm [--close-when PATH] COMMAND [ARGS...]: the smallest window manager the viewer's tests need.
// Xvfb has none, and GLFW minimises a window by asking the window manager (ICCCM's WM_CHANGE_STATE message), so
// under a bare Xvfb glfwIconifyWindow does nothing. This one takes over the root window, runs COMMAND, and until
// COMMAND exits maps the windows that ask to be mapped (WM_STATE NormalState), unmaps those that ask to be
// minimised (IconicState) and grants every configure request. With --close-when, once PATH exists it asks the
// last window it mapped to close, as a title bar's close button does (WM_PROTOCOLS WM_DELETE_WINDOW). It exits
// with COMMAND's status.
#include <X11/Xlib.h>
#include <X11/Xutil.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>

namespace {

void setState(Display* d, Atom wmState, Window w, long state) {
  long data[2] = {state, None};
  XChangeProperty(d, w, wmState, wmState, 32, PropModeReplace, reinterpret_cast<unsigned char*>(data), 2);
}

void handle(Display* d, const XEvent& e, Atom wmState, Atom changeState, Window& mapped) {
  if (e.type == MapRequest) {
    mapped = e.xmaprequest.window;
    XMapWindow(d, e.xmaprequest.window);
    setState(d, wmState, e.xmaprequest.window, NormalState);
  } else if (e.type == ConfigureRequest) {
    const XConfigureRequestEvent& r = e.xconfigurerequest;
    XWindowChanges c{r.x, r.y, r.width, r.height, r.border_width, r.above, r.detail};
    XConfigureWindow(d, r.window, static_cast<unsigned>(r.value_mask), &c);
  } else if (e.type == ClientMessage && e.xclient.message_type == changeState && e.xclient.data.l[0] == IconicState) {
    XUnmapWindow(d, e.xclient.window);
    setState(d, wmState, e.xclient.window, IconicState);
  }
}

void askToClose(Display* d, Window w) {
  XEvent e{};
  e.xclient.type = ClientMessage;
  e.xclient.window = w;
  e.xclient.message_type = XInternAtom(d, "WM_PROTOCOLS", False);
  e.xclient.format = 32;
  e.xclient.data.l[0] = static_cast<long>(XInternAtom(d, "WM_DELETE_WINDOW", False));
  e.xclient.data.l[1] = CurrentTime;
  XSendEvent(d, w, False, NoEventMask, &e);
  XFlush(d);
}

}  // namespace

int main(int argc, char** argv) {
  const char* closeWhen = nullptr;
  if (argc > 2 && std::strcmp(argv[1], "--close-when") == 0) closeWhen = argv[2], argc -= 2, argv += 2;
  if (argc < 2) {
    std::fprintf(stderr, "usage: stochspec_view_wm [--close-when PATH] COMMAND [ARGS...]\n");
    return 2;
  }
  Display* d = XOpenDisplay(nullptr);
  if (!d) {
    std::fprintf(stderr, "stochspec_view_wm: cannot open the display\n");
    return 2;
  }
  XSelectInput(d, DefaultRootWindow(d), SubstructureRedirectMask | SubstructureNotifyMask);
  XSync(d, False);  // the redirect is in place before COMMAND maps anything (a second manager fails here)
  const Atom wmState = XInternAtom(d, "WM_STATE", False), changeState = XInternAtom(d, "WM_CHANGE_STATE", False);
  const pid_t child = fork();
  if (child == 0) {
    close(ConnectionNumber(d));
    execvp(argv[1], argv + 1);
    std::perror(argv[1]);
    _exit(127);
  }
  Window mapped = None;
  for (;;) {
    int status = 0;
    if (waitpid(child, &status, WNOHANG) == child) return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
    if (closeWhen && mapped != None && access(closeWhen, F_OK) == 0) {
      askToClose(d, mapped);
      closeWhen = nullptr;
    }
    if (XPending(d) == 0) {
      pollfd p{ConnectionNumber(d), POLLIN, 0};
      poll(&p, 1, 50);
      continue;
    }
    XEvent e;
    XNextEvent(d, &e);
    handle(d, e, wmState, changeState, mapped);
  }
}
