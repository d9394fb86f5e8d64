// Long work (a render, simulation steps) on a thread of its own, while the calling thread, the
// GIL released between checks, lets Python's SIGINT handler run: PyErr_CheckSignals only runs
// handlers on the main thread, and only while it holds the GIL, so the work cannot run there.
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

#include "python/src/bindings.h"

namespace ala_python {

bool Interruptible::run(const std::function<void()>& work, std::atomic<bool>& stop) {
  std::mutex mutex;
  std::condition_variable doneChanged;
  bool done = false;
  std::exception_ptr failure;
  std::thread worker([&] {
    try {
      work();
    } catch (...) {
      failure = std::current_exception();
    }
    std::lock_guard lock(mutex);
    done = true;
    doneChanged.notify_all();
  });
  bool interrupted = false;
  for (;;) {
    {
      py::gil_scoped_release released;
      std::unique_lock lock(mutex);
      // Every 20 ms: a Ctrl-C is answered within a tile's time, and the checks cost nothing.
      if (doneChanged.wait_for(lock, std::chrono::milliseconds(20), [&] { return done; })) break;
    }
    if (!interrupted && PyErr_CheckSignals() != 0) {
      interrupted = true;
      PyErr_Fetch(&type_.ptr(), &value_.ptr(), &trace_.ptr());
      stop.store(true);
    }
  }
  worker.join();
  if (failure && !interrupted) std::rethrow_exception(failure);
  if (failure) {  // the interrupt's exception wins; the work's own is dropped
    try {
      std::rethrow_exception(failure);
    } catch (...) {
    }
  }
  return interrupted;
}

void Interruptible::raise(py::object result) {
  PyErr_NormalizeException(&type_.ptr(), &value_.ptr(), &trace_.ptr());
  if (value_ && !result.is_none()) PyObject_SetAttrString(value_.ptr(), "result", result.ptr());
  PyErr_Restore(type_.release().ptr(), value_.release().ptr(), trace_.release().ptr());
  throw py::error_already_set();
}

}  // namespace ala_python
