/* The FMI 2.0 logger callback for the qcar importer.
 *
 * fmi2CallbackLogger is printf-like (C-variadic), which stable Rust cannot define. This shim
 * formats the message with vsnprintf and hands the finished string to the Rust side through a
 * function pointer stored at the start of the componentEnvironment object, so the C code has no
 * link-time dependency on Rust symbols. Messages longer than the stack buffer are formatted again
 * into a heap buffer of the exact size, so nothing is cut.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

typedef void (*qcar_deliver_fn)(void *environment, const char *instance_name, int status,
                                const char *category, const char *message);

void qcar_fmi2_logger(void *environment, const char *instance_name, int status,
                      const char *category, const char *message, ...) {
    char buffer[1024];
    char *heap = NULL;
    const char *text = buffer;
    va_list args;
    va_list again;

    if (message == NULL) {
        text = "";
    } else {
        va_start(args, message);
        va_copy(again, args);
        int needed = vsnprintf(buffer, sizeof buffer, message, args);
        va_end(args);
        if (needed < 0) {
            text = message; /* an invalid format: show it unformatted rather than nothing */
        } else if ((size_t)needed >= sizeof buffer) {
            heap = malloc((size_t)needed + 1);
            if (heap != NULL) {
                vsnprintf(heap, (size_t)needed + 1, message, again);
                text = heap;
            }
        }
        va_end(again);
    }

    if (environment == NULL) {
        /* An FMU that drops componentEnvironment still gets its message seen. */
        fprintf(stderr, "[%s] status %d (%s): %s\n", instance_name ? instance_name : "?", status,
                category ? category : "", text);
    } else {
        qcar_deliver_fn deliver = *(qcar_deliver_fn *)environment;
        deliver(environment, instance_name, status, category, text);
    }
    free(heap);
}
