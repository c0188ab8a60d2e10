// Preloaded into an `spf` process by the writer kill tests (tests/core/test_WriterKill.cpp):
// SIGKILLs the process in the middle of writing one output, SPF_KILL_OUTPUT (its final path).
// The kill comes at the first of:
//  - a write() or writev() into "<output>.partial" (after that chunk: the partial file holds
//    part of the content), the middle of an atomic write;
//  - the rename of any file to <output> (just before it: all content is written elsewhere);
//  - an open of <output> itself for writing (just after it: a writer that writes in place
//    leaves a file under the final name, which the test then finds).
// What triggered the kill is written to SPF_KILL_NOTE (if set). Without SPF_KILL_OUTPUT the
// library does nothing. Built without sanitizers (it is loaded before their runtimes).
#ifndef _GNU_SOURCE
#define _GNU_SOURCE
#endif
#include <dlfcn.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/uio.h>
#include <unistd.h>

#include <atomic>
#include <string>

namespace
{
std::atomic<int> g_partialFd{-1};

const char* target() { return getenv("SPF_KILL_OUTPUT"); }

/** `path` with its directory resolved (the file itself need not exist); "" if the directory
 * does not exist. Relative paths are taken from the working directory. */
std::string resolved(int dirfd, const char* path)
{
	if (!path) return "";
	std::string p = path;
	if (p.empty()) return "";
	if (p[0] != '/')
	{
		char base[PATH_MAX];
		if (dirfd == AT_FDCWD || dirfd < 0)
		{
			if (!getcwd(base, sizeof(base))) return "";
		}
		else
		{
			const std::string link = "/proc/self/fd/" + std::to_string(dirfd);
			const ssize_t n = readlink(link.c_str(), base, sizeof(base) - 1);
			if (n <= 0) return "";
			base[n] = 0;
		}
		p = std::string(base) + "/" + p;
	}
	const auto slash = p.find_last_of('/');
	const std::string dir = slash == 0 ? "/" : p.substr(0, slash), name = p.substr(slash + 1);
	char real[PATH_MAX];
	if (!realpath(dir.c_str(), real)) return "";
	return std::string(real) + (std::string(real) == "/" ? "" : "/") + name;
}

bool isTarget(int dirfd, const char* path, const char* suffix)
{
	const char* t = target();
	if (!t) return false;
	const std::string want = resolved(AT_FDCWD, t);
	return !want.empty() && resolved(dirfd, path) == want + suffix;
}

[[noreturn]] void die(const char* why)
{
	if (const char* note = getenv("SPF_KILL_NOTE"))
	{
		using OpenFn = int (*)(const char*, int, ...);
		static const auto realOpen = reinterpret_cast<OpenFn>(dlsym(RTLD_NEXT, "open"));
		const int fd = realOpen(note, O_WRONLY | O_CREAT | O_TRUNC, 0644);
		if (fd >= 0)
		{
			using WriteFn = ssize_t (*)(int, const void*, size_t);
			static const auto realWrite = reinterpret_cast<WriteFn>(dlsym(RTLD_NEXT, "write"));
			realWrite(fd, why, strlen(why));
			close(fd);
		}
	}
	raise(SIGKILL);
	_exit(137);
}

bool writes(int flags) { return (flags & O_ACCMODE) != O_RDONLY || (flags & O_CREAT); }
bool writes(const char* mode) { return mode && (strchr(mode, 'w') || strchr(mode, 'a') || strchr(mode, '+')); }

int afterOpen(int fd, int dirfd, const char* path, bool forWriting)
{
	if (fd < 0 || !forWriting || !target()) return fd;
	if (isTarget(dirfd, path, "")) die("open of the final name for writing");
	if (isTarget(dirfd, path, ".partial")) g_partialFd = fd;
	return fd;
}

template <typename F>
F next(const char* name)
{
	return reinterpret_cast<F>(dlsym(RTLD_NEXT, name));
}

mode_t modeArg(int flags, va_list ap)
{
	return (flags & O_CREAT) || (flags & O_TMPFILE) == O_TMPFILE ? mode_t(va_arg(ap, int)) : 0;
}
}  // namespace

extern "C"
{
int open(const char* path, int flags, ...)
{
	va_list ap;
	va_start(ap, flags);
	const mode_t mode = modeArg(flags, ap);
	va_end(ap);
	static const auto real = next<int (*)(const char*, int, ...)>("open");
	return afterOpen(real(path, flags, mode), AT_FDCWD, path, writes(flags));
}
int open64(const char* path, int flags, ...)
{
	va_list ap;
	va_start(ap, flags);
	const mode_t mode = modeArg(flags, ap);
	va_end(ap);
	static const auto real = next<int (*)(const char*, int, ...)>("open64");
	return afterOpen(real(path, flags, mode), AT_FDCWD, path, writes(flags));
}
int openat(int dirfd, const char* path, int flags, ...)
{
	va_list ap;
	va_start(ap, flags);
	const mode_t mode = modeArg(flags, ap);
	va_end(ap);
	static const auto real = next<int (*)(int, const char*, int, ...)>("openat");
	return afterOpen(real(dirfd, path, flags, mode), dirfd, path, writes(flags));
}
int openat64(int dirfd, const char* path, int flags, ...)
{
	va_list ap;
	va_start(ap, flags);
	const mode_t mode = modeArg(flags, ap);
	va_end(ap);
	static const auto real = next<int (*)(int, const char*, int, ...)>("openat64");
	return afterOpen(real(dirfd, path, flags, mode), dirfd, path, writes(flags));
}
int creat(const char* path, mode_t mode)
{
	static const auto real = next<int (*)(const char*, mode_t)>("creat");
	return afterOpen(real(path, mode), AT_FDCWD, path, true);
}
FILE* fopen(const char* path, const char* mode)
{
	static const auto real = next<FILE* (*)(const char*, const char*)>("fopen");
	FILE* f = real(path, mode);
	if (f) afterOpen(fileno(f), AT_FDCWD, path, writes(mode));
	return f;
}
FILE* fopen64(const char* path, const char* mode)
{
	static const auto real = next<FILE* (*)(const char*, const char*)>("fopen64");
	FILE* f = real(path, mode);
	if (f) afterOpen(fileno(f), AT_FDCWD, path, writes(mode));
	return f;
}
ssize_t write(int fd, const void* buf, size_t n)
{
	static const auto real = next<ssize_t (*)(int, const void*, size_t)>("write");
	const ssize_t r = real(fd, buf, n);
	if (fd >= 0 && fd == g_partialFd && r > 0) die("write into the .partial file");
	return r;
}
ssize_t writev(int fd, const struct iovec* iov, int count)
{
	static const auto real = next<ssize_t (*)(int, const struct iovec*, int)>("writev");
	const ssize_t r = real(fd, iov, count);
	if (fd >= 0 && fd == g_partialFd && r > 0) die("write into the .partial file");
	return r;
}
int close(int fd)
{
	static const auto real = next<int (*)(int)>("close");
	if (fd >= 0 && fd == g_partialFd) g_partialFd = -1;
	return real(fd);
}
int rename(const char* from, const char* to)
{
	static const auto real = next<int (*)(const char*, const char*)>("rename");
	if (isTarget(AT_FDCWD, to, "")) die("rename to the final name");
	return real(from, to);
}
int renameat(int fromDir, const char* from, int toDir, const char* to)
{
	static const auto real = next<int (*)(int, const char*, int, const char*)>("renameat");
	if (isTarget(toDir, to, "")) die("rename to the final name");
	return real(fromDir, from, toDir, to);
}
}
