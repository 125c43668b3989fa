/* The fastest a request/response hand-over between two cores can be on this machine: two threads
 * (a process pair costs the same: the memory is shared either way) each spinning on one word,
 * the request and the answer carrying `words` 64-bit words at word `offset` of a 128-byte
 * aligned block (offset 1: in the cache line of the handshake word itself; 8: the next line).
 * No system call, no FMU, no bookkeeping: a floor for engine/src/isolate, whose coupled step
 * needs 4 such hand-overs (BENCHMARKS.md, "Isolated FMUs").
 *
 *     gcc -O2 -pthread scripts/handover_floor.c -o /tmp/handover_floor
 *     /tmp/handover_floor            # prints the round trip for a few layouts
 */
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <time.h>

#define ROUNDS 500000

static _Atomic long block[64] __attribute__((aligned(128)));
static int offset, words;

static void serve_rounds(void) {
    long sum = 0;
    for (int i = 0; i < ROUNDS; i++) {
        while (atomic_load_explicit(&block[0], memory_order_acquire) != 1) __builtin_ia32_pause();
        for (int k = 0; k < words; k++) sum += atomic_load_explicit(&block[offset + k], memory_order_relaxed);
        for (int k = 0; k < words; k++) atomic_store_explicit(&block[offset + k], sum + k, memory_order_relaxed);
        atomic_store_explicit(&block[0], 2, memory_order_seq_cst);
    }
}

static void *server(void *unused) {
    (void)unused;
    serve_rounds();
    return NULL;
}

static double round_trip_ns(int at, int n) {
    offset = at;
    words = n;
    atomic_store(&block[0], 0);
    pthread_t thread;
    pthread_create(&thread, NULL, server, NULL);
    struct timespec a, b;
    clock_gettime(CLOCK_MONOTONIC, &a);
    long sum = 0;
    for (int i = 0; i < ROUNDS; i++) {
        for (int k = 0; k < n; k++) atomic_store_explicit(&block[at + k], i + k, memory_order_relaxed);
        atomic_store_explicit(&block[0], 1, memory_order_seq_cst);
        while (atomic_load_explicit(&block[0], memory_order_acquire) != 2) __builtin_ia32_pause();
        for (int k = 0; k < n; k++) sum += atomic_load_explicit(&block[at + k], memory_order_relaxed);
    }
    clock_gettime(CLOCK_MONOTONIC, &b);
    pthread_join(thread, NULL);
    if (sum == 42) puts("");
    return ((b.tv_sec - a.tv_sec) * 1e9 + (b.tv_nsec - a.tv_nsec)) / ROUNDS;
}

int main(void) {
    const int layouts[][2] = {{1, 0}, {1, 7}, {8, 8}, {8, 16}, {32, 8}};
    for (unsigned i = 0; i < sizeof layouts / sizeof layouts[0]; i++) {
        int at = layouts[i][0], n = layouts[i][1];
        printf("%2d words at word %2d: %6.1f ns per request and answer\n", n, at, round_trip_ns(at, n));
    }
    return 0;
}
