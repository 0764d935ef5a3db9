/* ph_profile_choose: the one rule of every mode for the profile a robot
 * runs with, and its messages as the user named the profile. */
#include <criterion/criterion.h>
#include <string.h>

#include "physics/ph_profile.h"

Test(profile_choose, no_name_is_the_module_types_default)
{
    sh_err err = {0};
    cr_assert_eq(ph_profile_choose(NULL, MT_ATRON, "r", "profile", "e.yaml", 3, &err),
                 ph_profile_default(MT_ATRON));
    cr_assert_eq(ph_profile_choose("", MT_MTRAN, "r", "profile", "e.yaml", 3, &err),
                 ph_profile_default(MT_MTRAN));
}

Test(profile_choose, a_fitting_profile_is_taken)
{
    sh_err err = {0};
    const ph_profile *p = ph_profile_choose("ussr-mtran", MT_MTRAN, "walker", "--profile", "w.yaml",
                                            0, &err);
    cr_assert_not_null(p, "%s", err.msg);
    cr_assert_str_eq(p->name, "ussr-mtran");
}

Test(profile_choose, an_unknown_name_is_refused_at_its_line)
{
    sh_err err = {0};
    cr_assert_null(ph_profile_choose("bullet", MT_ATRON, "crawler", "profile", "e.yaml", 3, &err));
    cr_assert(strncmp(err.msg, "e.yaml:3: unknown physics profile \"bullet\" (fix: use one of ussr, ",
                      60) == 0, "%s", err.msg);
}

Test(profile_choose, a_profile_for_other_modules_is_refused_as_the_user_named_it)
{
    sh_err err = {0};
    cr_assert_null(ph_profile_choose("ussr-mtran", MT_ATRON, "atron-crawler", "profile", "e.yaml", 5,
                                     &err));
    cr_assert_str_eq(err.msg, "e.yaml:5: physics profile ussr-mtran is made for M-TRAN robots, but "
                     "atron-crawler is made of atron modules (fix: use a profile for them, e.g. "
                     "ussr-asran, or leave profile out)");
    cr_assert_null(ph_profile_choose("ussr-mtran", MT_ATRON, "atron-crawler", "--profile",
                                     "robots/atron-crawler.yaml", 0, &err));
    cr_assert_str_eq(err.msg, "robots/atron-crawler.yaml: --profile ussr-mtran is made for M-TRAN "
                     "robots, but atron-crawler is made of atron modules (fix: use a profile for "
                     "them, e.g. ussr-asran, or leave --profile out)");
}
