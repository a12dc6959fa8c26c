/* The header compiles as strict C11 and links from C: prints the size and alignment of every
 * struct of the ABI and the offsets of the fields a caller fills in, which the test
 * tests/c_header_layout_matches_rust.rs compares with Rust's layout. */
#include <stdalign.h>
#include <stddef.h>
#include <stdio.h>

#include "satrise.h"

#define LAYOUT(T) printf("%s %zu %zu\n", #T, sizeof(T), alignof(T))
#define OFFSET(T, f) printf("%s.%s %zu\n", #T, #f, offsetof(T, f))

int main(void) {
    LAYOUT(SatriseF64);
    LAYOUT(SatriseF32);
    LAYOUT(SatriseGainsF64);
    LAYOUT(SatriseGainsF32);
    LAYOUT(SatriseBoundsF64);
    LAYOUT(SatriseBoundsF32);
    LAYOUT(SatriseCheckF64);
    LAYOUT(SatriseCheckF32);
    LAYOUT(SatriseHurwitzCheckF64);
    LAYOUT(SatriseHurwitzCheckF32);
    LAYOUT(SatriseConditionReportF64);
    LAYOUT(SatriseConditionReportF32);
    LAYOUT(SatriseDesignSpecF64);
    LAYOUT(SatriseDesignSpecF32);
    LAYOUT(SatriseDesignF64);
    LAYOUT(SatriseDesignF32);
    LAYOUT(SatriseErrorDetail);
    LAYOUT(SatriseStatus);
    LAYOUT(SatriseMode);
    OFFSET(SatriseGainsF64, gamma1);
    OFFSET(SatriseGainsF64, beta);
    OFFSET(SatriseGainsF32, gamma1);
    OFFSET(SatriseGainsF32, beta);
    OFFSET(SatriseErrorDetail, which);
    OFFSET(SatriseErrorDetail, joint);
    OFFSET(SatriseErrorDetail, message);
    OFFSET(SatriseConditionReportF64, hurwitz);
    OFFSET(SatriseConditionReportF64, all_hold_and_hurwitz);
    OFFSET(SatriseDesignF64, report);
    OFFSET(SatriseDesignSpecF64, beta);
    printf("version %s\n", satrise_version());
    return 0;
}
