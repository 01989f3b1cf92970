"""Analysis: pure pandas in, DataFrame out (aggregates, paired tests, effect sizes, ranks)."""
