/* A stand-in for Windows' bcryptprimitives.dll, for running the project's Windows programs
 * under Wine 8 only (Debian 12's Wine, which has no such DLL). Rust's standard library,
 * built for Windows 10 and later, imports ProcessPrng from it (the random keys of HashMap);
 * every Windows 10 and 11 machine has the real DLL, which this file is not shipped beside.
 * `cargo xtask test` compiles it with mingw-w64's gcc into target/wine-stub/ and copies it
 * next to the .exe programs it runs under Wine, where the loader finds it first.
 *
 * ProcessPrng(data, len) fills data with len random bytes and returns TRUE; here through
 * RtlGenRandom (advapi32's SystemFunction036), which Wine implements. */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T len)
{
    while (len > 0) {
        ULONG chunk = len > 0x10000000 ? 0x10000000 : (ULONG)len;
        if (!SystemFunction036(data, chunk))
            return FALSE;
        data += chunk;
        len -= chunk;
    }
    return TRUE;
}
