# macro: deal.II Cosserat FE model (issue 4).
