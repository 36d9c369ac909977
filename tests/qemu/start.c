/* The least a C program needs on QEMU's MPS2 boards (mps2-an386: Cortex-M4F,
 * mps2-an500: Cortex-M7): a vector table, the FPU on, .bss zeroed, main, and
 * ARM semihosting for output and the exit status (qemu-system-arm -semihosting).
 * No libc I/O: the test drivers print their numbers' bits in hex. */

extern int main(void);
extern unsigned long __bss_start__, __bss_end__, __stack_top;
void put(const char *text);
void reset(void);
void fault(void);

__attribute__((section(".vectors"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))&__stack_top, reset, fault, fault, fault, fault, fault, 0, 0, 0, 0, fault, fault, 0, fault, fault
};

static int semihost(int op, const void *arg)
{
    register int r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void put(const char *text)
{
    (void)semihost(0x04, text);               /* SYS_WRITE0 */
}

static void stop(int code)
{
    static unsigned long block[2];
    block[0] = 0x20026UL;                     /* ADP_Stopped_ApplicationExit */
    block[1] = (unsigned long)code;
    (void)semihost(0x20, block);              /* SYS_EXIT_EXTENDED */
    for (;;) {
    }
}

void fault(void)
{
    put("FAULT\n");
    stop(3);
}

void reset(void)
{
    unsigned long *p;
    *(volatile unsigned long *)0xE000ED88UL |= 0xFUL << 20;     /* CPACR: CP10 and CP11 on */
    __asm__ volatile("dsb\n\tisb" ::: "memory");
    for (p = &__bss_start__; p < &__bss_end__; ++p) {
        *p = 0;
    }
    stop(main());
}
