# rac_nnc: the learning domain (owned by the NNC work; see issue "NNC").
