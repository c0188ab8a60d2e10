#pragma once

namespace spf
{
/** Registers every serializable class of the library with MRPT's RTTI (idempotent).
 * The library also does this when it is loaded; executables call it from main() so that
 * the linker (--as-needed) keeps the library, and with it the registrations. */
void registerAllClasses();
}  // namespace spf
