"""rotormj.case"""
