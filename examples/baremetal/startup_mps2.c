/*
 * Minimal Cortex-M start-up for running examples/baremetal/main.c under
 * qemu-system-arm -M mps2-an386 / mps2-an500 -semihosting (tools/cross-test.sh): vector table, FPU on,
 * .data/.bss set up, main, then the result reported by Arm semihosting (SYS_WRITE0 and
 * SYS_EXIT). Not part of the library; no libc.
 */
#include <stdint.h>

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
int main(void);
void reset_handler(void);
void fault_handler(void);

static int semihost(int op, const void *arg)
{
    register int r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

static void report(const char *msg, int ok)
{
    semihost(0x04, msg);                                /* SYS_WRITE0 */
    /* SYS_EXIT: ADP_Stopped_ApplicationExit (exit 0) or RunTimeErrorUnknown (exit 1) */
    semihost(0x18, (const void *)(uintptr_t)(ok ? 0x20026 : 0x20023));
    for (;;) {
    }
}

void fault_handler(void)
{
    report("baremetal: hard fault\n", 0);
}

__attribute__((section(".vectors"), used))
static void (*const vectors[16])(void) = {
    (void (*)(void))(uintptr_t)&_estack, reset_handler, fault_handler, fault_handler,
    fault_handler, fault_handler, fault_handler, 0, 0, 0, 0, fault_handler, fault_handler, 0,
    fault_handler, fault_handler,
};

void reset_handler(void)
{
    uint32_t *src = &_sidata, *dst;
    /* CPACR: full access to CP10/CP11 (the FPU) before any floating-point instruction */
    *(volatile uint32_t *)0xE000ED88u |= 0xFu << 20;
    __asm__ volatile("dsb\n\tisb" ::: "memory");
    for (dst = &_sdata; dst < &_edata;)
        *dst++ = *src++;
    for (dst = &_sbss; dst < &_ebss;)
        *dst++ = 0;
    if (main() == 0)
        report("baremetal example: OK (F from cameras == 8-point F)\n", 1);
    report("baremetal example: FAILED\n", 0);
}
