/* The profile file (profiles.yaml, beside this file) as a NUL-ended string,
 * ph_profile_text: the profiles are data, and the binary needs no file at
 * run time. The assembler finds the file through -Isim_host/physics. */
    .section .rodata
    .globl ph_profile_text
    .type ph_profile_text, @object
ph_profile_text:
    .incbin "profiles.yaml"
    .byte 0
    .size ph_profile_text, . - ph_profile_text
    .section .note.GNU-stack, "", @progbits
