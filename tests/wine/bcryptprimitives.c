/* Test scaffolding for running qcar.exe under wine, never packaged in an FMU.
 *
 * Rust's std (1.78 and later) takes its random numbers from ProcessPrng in bcryptprimitives.dll,
 * which every Windows 10 has but Debian 12's wine 8.0 does not: without it neither qcar.exe nor
 * the FMUs' DLLs load. Placed beside the executable, this stand-in is found first and gives the
 * same bytes source Windows' own ProcessPrng wraps, RtlGenRandom (advapi32's SystemFunction036).
 */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG chunk = length > 0x7fffffff ? 0x7fffffff : (ULONG)length;
        if (!SystemFunction036(data, chunk)) {
            return FALSE;
        }
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
