<robot name="r"><link name="ÿþ"/></robot>
