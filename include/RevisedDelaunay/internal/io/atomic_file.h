// Output files that are complete or absent: write a temporary sibling, then
// rename it over the target (rename is atomic within one directory on POSIX).
#ifndef REVISED_DELAUNAY_INTERNAL_ATOMIC_FILE_H
#define REVISED_DELAUNAY_INTERNAL_ATOMIC_FILE_H

#include <RevisedDelaunay/Errors.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <locale>
#include <ostream>
#include <string>
#include <system_error>
#include <utility>

#ifdef _WIN32
#include <process.h>
#else
#include <unistd.h>
#endif

namespace RevisedDelaunay {
namespace internal {

/*!
 * \brief One output file written through a temporary file.
 *
 * The constructor checks that the target's directory exists and opens
 * `<path>.tmp.<pid>.<n>` next to it; `stream()` is imbued with the classic
 * "C" locale and set to 17 significant digits so that numbers are written the
 * same way everywhere and doubles survive a round trip. `commit()` closes the
 * stream, checks that every byte was written and renames the temporary file
 * onto `path`. If the object is destroyed without a successful `commit()`
 * (an exception in between), the temporary file is removed and `path` is
 * left untouched. Every failure throws `Output_error` naming `path` and the
 * reason.
 *
 * Two-phase use (`close()` on several files, then `commit()` on each) lets a
 * writer of several files (TetGen) rename nothing unless all were written.
 */
class Atomic_output_file
{
public:
  explicit Atomic_output_file(std::string path) : m_path(std::move(path))
  {
    namespace fs = std::filesystem;
    if(m_path.empty())
      throw Output_error("cannot write a file with an empty path");
    const fs::path target(m_path);
    const fs::path dir = target.parent_path();
    std::error_code ec;
    if(!dir.empty() && !fs::is_directory(dir, ec))
      fail("directory '" + dir.string() + "' does not exist");

    // A name no other writer (other process, other thread) uses at the same
    // time, so that concurrent writers of one path never share a temp file.
    static std::atomic<unsigned long> counter{0};
    m_temp = m_path + ".tmp." + std::to_string(process_id()) + "." + std::to_string(counter++);

    m_stream.open(m_temp, std::ios::out | std::ios::trunc | std::ios::binary);
    if(!m_stream)
    {
      const int err = errno;
      fail("cannot create temporary file '" + m_temp + "': " + reason(err));
    }
    m_stream.imbue(std::locale::classic());
    m_stream.precision(17);
  }

  Atomic_output_file(const Atomic_output_file&) = delete;
  Atomic_output_file& operator=(const Atomic_output_file&) = delete;

  ~Atomic_output_file()
  {
    if(!m_committed)
    {
      if(m_stream.is_open())
        m_stream.close();
      std::remove(m_temp.c_str());
    }
  }

  /// The stream to write the file's content to.
  std::ostream& stream() { return m_stream; }

  const std::string& path() const { return m_path; }
  const std::string& temporary_path() const { return m_temp; }

  /// Flushes and closes the temporary file; throws if anything was lost.
  void close()
  {
    if(!m_stream.is_open())
      return;
    errno = 0; // so that a stale errno is not reported as the cause
    m_stream.flush();
    const bool ok = bool(m_stream);
    const int err = errno;
    m_stream.close();
    if(!ok || m_stream.fail())
      fail("write error on temporary file '" + m_temp + "': " + reason(err));
  }

  /// Closes the temporary file if needed and renames it onto `path()`.
  void commit()
  {
    close();
    if(std::rename(m_temp.c_str(), m_path.c_str()) != 0)
    {
      const int err = errno;
      std::remove(m_temp.c_str());
      fail("cannot rename temporary file '" + m_temp + "': " + reason(err));
    }
    m_committed = true;
  }

  /// Throws `Output_error("cannot write '<path>': <what>")`.
  [[noreturn]] void fail(const std::string& what) const
  {
    throw Output_error("cannot write '" + m_path + "': " + what);
  }

private:
  static long process_id()
  {
#ifdef _WIN32
    return static_cast<long>(_getpid());
#else
    return static_cast<long>(getpid());
#endif
  }

  static std::string reason(int err)
  {
    return err != 0 ? std::string(std::strerror(err)) : std::string("unknown error");
  }

  std::string m_path;
  std::string m_temp;
  std::ofstream m_stream;
  bool m_committed = false;
};

/*!
 * Writes `path` atomically: `body(std::ostream&)` produces the content. Any
 * exception from `body` is reported as an `Output_error` naming `path`
 * (an `Output_error` passes through unchanged); the temporary file is removed
 * and `path` is left as it was.
 */
template <class Body>
void write_file_atomically(const std::string& path, Body&& body)
{
  Atomic_output_file file(path);
  try
  {
    body(file.stream());
  }
  catch(const Output_error&)
  {
    throw;
  }
  catch(const std::exception& e)
  {
    file.fail(e.what());
  }
  file.commit();
}

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_ATOMIC_FILE_H
